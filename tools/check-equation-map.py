#!/usr/bin/python3
"""Checks docs/equations.md, the page that maps the paper's equations to the code, against the API
reference Doxygen generated (its XML), the paper notes and the tests.

It fails, naming what is wrong, when
- an equation of the notes has no section on the page (or the page has one the notes lack);
- a castaway:: name on the page is not in the reference;
- a symbol a section says implements its equation is not declared in a header that section names,
  or a section names a header the reference does not hold;
- a section names no symbol without saying "Not implemented", or names no test;
- a test the page names is not in the test sources;
- Doxygen warned about its input (the warnings are listed).

The test docs.equation_map runs Doxygen into a scratch folder and then this script. By hand, after
`make docs`:
  /usr/bin/python3 tools/check-equation-map.py --xml build/docs/api/xml --page docs/equations.md \
      --notes ../shared/paper/NOTES.md --tests tests --tests python/tests
"""

import argparse
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

# "(13)–(17)" or "(5)": one equation number or a range of them.
EQUATION = re.compile(r"\((\d+)\)(?:\s*[–-]\s*\((\d+)\))?")
SECTION = re.compile(r"^## Eq\. (\(\d+\)(?:\s*[–-]\s*\(\d+\))?)", re.M)
QUALIFIED = re.compile(r"castaway(?:::[A-Za-z_~][A-Za-z0-9_]*)+")
REF = re.compile(r"\\ref\s+(castaway(?:::[A-Za-z_~][A-Za-z0-9_]*)+)")
HEADER = re.compile(r"castaway/(?:core|geo|scenario|report)/[A-Za-z0-9_]+\.hpp")
CODE_SPAN = re.compile(r"`([^`]+)`")
GTEST_NAME = re.compile(r"^([A-Z][A-Za-z0-9_]*)\.([A-Z][A-Za-z0-9_]*|\*)$")
PYTEST_NAME = re.compile(r"^(test_[A-Za-z0-9_]*\.py)::(test_[A-Za-z0-9_]*)$")


def equation_numbers(text):
    numbers = set()
    for first, last in EQUATION.findall(text):
        numbers.update(range(int(first), int(last or first) + 1))
    return numbers


def notes_equations(text):
    """The equations the notes restate: the numbers that open a bullet, "- (2)(3) Update: …", and
    those of a heading, "## Vehicle (13)–(17)" (not a year in the prose, "(2003)")."""
    numbers = set()
    for line in text.splitlines():
        bullet = re.match(r"^\s*[-*]\s+((?:\(\d+\)\s*(?:[–-]\s*)?)+)", line)
        if bullet:
            numbers |= equation_numbers(bullet.group(1))
        elif line.startswith("#"):
            numbers |= equation_numbers(line)
    return numbers


def reference_symbols(xml_dir):
    """Qualified name -> set of headers that declare it, and the headers the reference holds."""
    symbols, headers = {}, set()
    index = ET.parse(xml_dir / "index.xml").getroot()
    for compound in index.findall("compound"):
        kind = compound.get("kind")
        if kind not in ("class", "struct", "union", "namespace", "file"):
            continue
        definition = ET.parse(xml_dir / (compound.get("refid") + ".xml")).getroot().find("compounddef")
        location = definition.find("location")
        where = location.get("file") if location is not None else None
        if kind == "file":
            headers.add(where)
            continue
        name = definition.findtext("compoundname")
        if kind != "namespace":  # a namespace is declared in every header that opens it
            symbols.setdefault(name, set()).add(where)
        else:
            symbols.setdefault(name, set())
        for member in definition.iter("memberdef"):
            member_location = member.find("location").get("file")
            qualified = name + "::" + member.findtext("name")
            symbols.setdefault(qualified, set()).add(member_location)
            for value in member.findall("enumvalue"):
                symbols.setdefault(qualified + "::" + value.findtext("name"), set()).add(member_location)
    return symbols, headers


def test_names(test_dirs):
    """GoogleTest names as CTest lists them (Suite.Name) and pytest ids (file.py::test_name)."""
    gtests, pytests = set(), set()
    for directory in test_dirs:
        for source in sorted(directory.rglob("*.cpp")):
            text = source.read_text(encoding="utf-8", errors="replace")
            for suite, name in re.findall(r"\bTEST(?:_F|_P)?\(\s*(\w+)\s*,\s*(\w+)\s*\)", text):
                gtests.add(f"{suite}.{name}")
        for source in sorted(directory.rglob("test_*.py")):
            text = source.read_text(encoding="utf-8", errors="replace")
            for name in re.findall(r"^def (test_\w+)\(", text, re.M):
                pytests.add(f"{source.name}::{name}")
    return gtests, pytests


def bullets(body):
    """The section's bullets as (label, text), continuation lines joined."""
    items, current = [], None
    for line in body.splitlines():
        if line.startswith("- "):
            current = [line[2:]]
            items.append(current)
        elif current is not None and line.startswith("  ") and line.strip():
            current.append(line.strip())
        else:
            current = None
    result = []
    for item in items:
        text = " ".join(item)
        label, _, rest = text.partition(":")
        result.append((label.strip(), rest.strip()))
    return result


def check(args):
    problems = []
    page = args.page.read_text(encoding="utf-8")
    notes = args.notes.read_text(encoding="utf-8")
    symbols, headers = reference_symbols(args.xml)
    gtests, pytests = test_names(args.tests)
    suites = {name.split(".")[0] for name in gtests}

    wanted = notes_equations(notes)
    if not wanted:
        problems.append(f"{args.notes}: no equation numbers found")

    # Every castaway:: name on the page is in the reference.
    for name in sorted(set(QUALIFIED.findall(page))):
        if name not in symbols:
            problems.append(f"{args.page.name}: {name} is not in the API reference")

    # Every test named on the page exists: `Suite.Name`, `Suite.*` or `test_file.py::test_name`.
    def named_tests(text):
        return [span for span in CODE_SPAN.findall(text) if GTEST_NAME.match(span) or PYTEST_NAME.match(span)]

    for span in sorted(set(named_tests(page))):
        gtest = GTEST_NAME.match(span)
        if gtest:
            known = gtest.group(1) in suites if gtest.group(2) == "*" else span in gtests
        else:
            known = span in pytests
        if not known:
            problems.append(f"{args.page.name}: test {span} is not in the test sources")

    covered = set()
    starts = list(SECTION.finditer(page))
    for n, start in enumerate(starts):
        label = "Eq. " + start.group(1)
        numbers = equation_numbers(start.group(1))
        for number in sorted(numbers & covered):
            problems.append(f"{args.page.name}: {label}: equation ({number}) has another section too")
        covered |= numbers
        end = page.find("\n## ", start.end())
        body = page[start.end(): end if end >= 0 else len(page)]
        items = dict(bullets(body))
        implemented = items.get("Implemented by")
        named_headers = set(HEADER.findall(items.get("Headers", "") + " " + items.get("Header", "")))
        tested = items.get("Tested by")
        if implemented is None:
            problems.append(f"{args.page.name}: {label}: no 'Implemented by' line")
            implemented = ""
        if not named_headers:
            problems.append(f"{args.page.name}: {label}: no 'Headers' line naming a castaway/<layer>/ header")
        for header in sorted(named_headers - headers):
            problems.append(f"{args.page.name}: {label}: header {header} is not in the API reference")
        refs = REF.findall(implemented)
        if not refs and "Not implemented" not in implemented:
            problems.append(f"{args.page.name}: {label}: names no symbol and does not say 'Not implemented'")
        for name in refs:
            declared = symbols.get(name)
            if declared is not None and not declared & named_headers:
                problems.append(
                    f"{args.page.name}: {label}: {name} is declared in {', '.join(sorted(declared))}, "
                    f"not in a header the section names ({', '.join(sorted(named_headers))})")
        if tested is None or not named_tests(tested):
            problems.append(f"{args.page.name}: {label}: names no test")

    for number in sorted(wanted - covered):
        problems.append(f"{args.page.name}: equation ({number}) of {args.notes.name} has no section")
    for number in sorted(covered - wanted):
        problems.append(f"{args.page.name}: equation ({number}) is not in {args.notes.name}")

    if args.warnings is not None:
        warnings = [line for line in args.warnings.read_text(encoding="utf-8").splitlines() if line.strip()]
        if warnings:
            problems.append(f"Doxygen printed {len(warnings)} warning line(s) about its input:")
            problems.extend("  " + line for line in warnings)

    if problems:
        print("\n".join(problems), file=sys.stderr)
        return 1
    print(f"{args.page.name}: equations ({min(covered)})–({max(covered)}) of {args.notes.name} in "
          f"{len(starts)} sections; {len(set(QUALIFIED.findall(page)))} names found in the reference")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--xml", type=Path, required=True, help="Doxygen's XML output folder")
    parser.add_argument("--page", type=Path, required=True, help="docs/equations.md")
    parser.add_argument("--notes", type=Path, required=True, help="the paper notes, NOTES.md")
    parser.add_argument("--tests", type=Path, action="append", default=[], help="a folder of test sources")
    parser.add_argument("--warnings", type=Path, help="what Doxygen printed on standard error")
    args = parser.parse_args()
    for path in [args.xml / "index.xml", args.page, args.notes, *args.tests]:
        if not path.exists():
            print(f"check-equation-map: {path} does not exist", file=sys.stderr)
            return 2
    return check(args)


if __name__ == "__main__":
    sys.exit(main())
