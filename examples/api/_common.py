"""What the Python examples share with their C++ twins: key numbers printed as `name = value`
(17 significant digits, as the C++ examples print them), and checks that end the run with status 1."""
import sys

failed = []


def value(name, x):
    print(f"{name} = {float(x):.17g}")


def check(ok, what):
    print(("check passed: " if ok else "CHECK FAILED: ") + what)
    if not ok:
        failed.append(what)


def finish():
    sys.exit(1 if failed else 0)
