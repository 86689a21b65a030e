#!/usr/bin/env python3
"""No source spells a declared name twice (issue 24, part 1).

Every name table (`std::array<Named<T>, N> kNAME{{{"name", T::value}, ...}}`, names.hpp, and
the study spec's `std::array<SpecThreshold, N> kSpecThresholds{{{"key", ...}, ...}}`) is
found in include/ and src/, and each of its names must appear as a string literal ("name") in
the code of src/, include/ and app/ exactly once: in its table. Comments are not code. The
per-DOF axis names are checked the same way as a sequence. Run by ctest (`spelled_once`, label
layout) with the source tree as its argument; exits 1 naming every second spelling.
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
sources = sorted(p for d in ("src", "include", "app") for p in (root / d).rglob("*")
                 if p.suffix in (".hpp", ".cpp", ".h", ".in") and p.is_file())


def code_of(text):
    """The text without comments (// to the end of the line, /* ... */), strings kept."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(text[i:j + 1])
            i = j + 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            out.append("\n" * text.count("\n", i, n if j < 0 else j))
            i = n if j < 0 else j + 2
        elif text.startswith('R"', i):  # a raw string: kept whole
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(text[i:j])
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


code = {p: code_of(p.read_text()) for p in sources}
# The tables of names: Named<T> arrays, and the declarations whose first member is a key
# (SpecThreshold: a study spec's keys).
table_re = re.compile(r"std::array<(Named<[\w:]+>|SpecThreshold),\s*\w+>\s+(k\w+)\{\{(.*?)\}\};",
                      re.S)
entry_re = re.compile(r'\{\s*"([^"]+)"\s*,')
names = {}
for path, text in code.items():
    for m in table_re.finditer(text):
        for entry in entry_re.finditer(m.group(3)):
            names.setdefault(entry.group(1), []).append(f"{path.relative_to(root)} ({m.group(2)})")
if not names:
    print("spelled_once: no name table found (names.hpp's Named<T> arrays)")
    sys.exit(1)

problems = []
for name, tables in sorted(names.items()):
    literal = f'"{name}"'
    where = [f"{p.relative_to(root)}:{text.count(chr(10), 0, m.start()) + 1}"
             for p, text in code.items() for m in re.finditer(re.escape(literal), text)]
    if len(where) != 1:
        problems.append(f"{literal} is spelled {len(where)} times (declared in "
                        f"{', '.join(tables)}): {', '.join(where)}")

sequences = {"the per-DOF axes": r'"x",\s*"y",\s*"z",\s*"psi"',
             "the per-DOF velocity axes": r'"u",\s*"v",\s*"w",\s*"r"'}
for what, pattern in sequences.items():
    where = [f"{p.relative_to(root)}:{text.count(chr(10), 0, m.start()) + 1}"
             for p, text in code.items() for m in re.finditer(pattern, text)]
    if len(where) != 1:
        problems.append(f"{what} are spelled {len(where)} times: {', '.join(where)}")

for p in problems:
    print("spelled_once:", p)
if problems:
    sys.exit(1)
print(f"spelled_once: {len(names)} names of {len(sources)} files, each spelled once; "
      f"{len(sequences)} axis lists once")
