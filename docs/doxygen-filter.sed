# Doxygen's input filter for the public headers (docs/Doxyfile.in): what Doxygen reads, not what the
# compiler does. Line numbers are kept, so warnings point at the header's own lines.
#
# Each header opens with `#pragma once` and then a //! block that describes the whole header. Read as
# it is, Doxygen gives that block to the next declaration, the castaway namespace, and every
# header's description piles up there: `#pragma once` (which Doxygen ignores anyway) becomes
# `//! \file`, and the block documents its file.
1s|^#pragma once$|//! \\file|
# A //! block's first sentence is its brief, and a dot followed by a space ends a sentence: the
# abbreviations the headers use mid-sentence get the escaped space Doxygen reads as a plain one.
/\/\/!/s/\b\(Eqs\?\|Fig\|Figs\|Sect\|e\.g\|i\.e\|cf\|vs\)\. /\1.\\ /g
