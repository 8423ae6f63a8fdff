#!/usr/bin/python3
"""Compares the summary.json and evaluation.json files of two trees of castaway outputs
(tools/run-examples.sh), field by field, every field but the timings: a restructuring must leave
every number as it was.

Usage: tools/compare-summaries.py [--allow-added] BEFORE_DIR AFTER_DIR
Exit status 0 when every summary.json and evaluation.json under BEFORE_DIR has an identical twin under AFTER_DIR,
1 otherwise (the differences are listed), 2 for a bad command line. With --allow-added, keys the
after tree adds (a new output field) are listed once each but do not count as differences: every
value that was there must still be there, unchanged."""
import json
import pathlib
import sys

IGNORED = {"timing_s", "seconds"}  # wall-clock times differ from run to run


def differences(a, b, path="", added=None):
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            if key in IGNORED and path == "":
                continue
            if key not in a and added is not None:
                added.add(f"{path}/{key}")
            elif key not in a or key not in b:
                yield f"{path}/{key}: only in {'after' if key in b else 'before'}"
            else:
                yield from differences(a[key], b[key], f"{path}/{key}", added)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            yield f"{path}: {len(a)} items before, {len(b)} after"
        for k, (x, y) in enumerate(zip(a, b)):
            yield from differences(x, y, f"{path}[{k}]", added)
    elif a != b or type(a) is not type(b):
        yield f"{path}: {a!r} before, {b!r} after"


def main(argv):
    allow_added = "--allow-added" in argv[1:]
    argv = [a for a in argv if a != "--allow-added"]
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    added = set() if allow_added else None
    before, after = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    files = sorted(list(before.rglob("summary.json")) + list(before.rglob("evaluation.json")))
    if not files:
        print(f"{before}: no summary.json or evaluation.json", file=sys.stderr)
        return 2
    failed = 0
    for old in files:
        new = after / old.relative_to(before)
        if not new.exists():
            print(f"{new}: missing")
            failed += 1
            continue
        found = list(differences(json.loads(old.read_text()), json.loads(new.read_text()), "", added))
        for line in found[:20]:
            print(f"{old.relative_to(before)}: {line}")
        if len(found) > 20:
            print(f"{old.relative_to(before)}: ... {len(found) - 20} more differences")
        failed += bool(found)
    for key in sorted(added or ()):
        print(f"added in after: {key}")
    print(f"{len(files) - failed} of {len(files)} files identical (timings aside"
          f"{', added keys allowed' if allow_added else ''})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
