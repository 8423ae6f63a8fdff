#!/usr/bin/python3
"""Writes the HTML reference of the castaway Python package into OUT_DIR, one page per module
(castaway.html, castaway._castaway.html, castaway.plot.html, ...), with pydoc from the package as
built: PYTHONPATH must hold it (build/python). `make docs` runs it (the docs_python target).

pydoc reads the docstrings the module holds, which for its C++ part are those python/src/*.cpp
gives pybind11, with the signatures pybind11 writes; the type stub _castaway.pyi has the signatures
but few of the docstrings, and Doxygen reads neither the C++ docstrings nor the stubs' types well.
"""

import importlib
import os
import pkgutil
import pydoc
import sys


def main():
    if len(sys.argv) != 2:
        print("usage: python-reference.py OUT_DIR", file=sys.stderr)
        return 2
    os.makedirs(sys.argv[1], exist_ok=True)
    os.chdir(sys.argv[1])  # pydoc writes each page into the working folder
    import castaway

    names = ["castaway"] + sorted(m.name for m in pkgutil.walk_packages(castaway.__path__, "castaway."))
    for name in names:
        # A module that does not import fails here, with its traceback (pydoc itself would only print it).
        pydoc.writedoc(importlib.import_module(name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
