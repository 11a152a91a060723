#!/usr/bin/env python3
"""The folders are libraries stacked one way: a file may include headers of
its own folder and of the libraries its folder links (directly or through
them), as the folders' CMakeLists.txt say. Every project include names its
folder ("accel/blas.h"). Prints each violation and exits 1 if there is one.

usage: layering_test.py SOURCE_ROOT"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
folders = sorted(p.parent.name for p in root.glob("*/CMakeLists.txt") if p.parent.name != "tests")

# Libraries each folder defines, and the tessera_* libraries it links.
defined, linked = {}, {}
for f in folders:
    text = (root / f / "CMakeLists.txt").read_text()
    defined[f] = set(re.findall(r"add_(?:library|executable)\(\s*([\w-]+)", text))
    links = set()
    for args in re.findall(r"target_link_libraries\(([^)]*)\)", text):
        links.update(re.findall(r"\b(tessera_\w+)\b", args))
    linked[f] = links
owner = {lib: f for f, libs in defined.items() for lib in libs}
deps = {f: {owner[l] for l in linked[f] if l in owner and owner[l] != f} for f in folders}


def closure(f, seen=None):
    seen = set() if seen is None else seen
    for d in deps[f]:
        if d not in seen:
            seen.add(d)
            closure(d, seen)
    return seen


errors = []
for f in folders:
    below = closure(f)
    if f in below:
        errors.append(f"{f}/: its libraries link back to it (a cycle: {sorted(deps[f])})")
    for src in sorted((root / f).rglob("*")):
        if src.suffix not in (".h", ".cpp"):
            continue
        for n, line in enumerate(src.read_text().splitlines(), 1):
            m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
            if not m:
                continue
            inc = m.group(1)
            top = inc.split("/")[0]
            where = f"{src.relative_to(root)}:{n}"
            if "/" not in inc:
                errors.append(f'{where}: #include "{inc}" names no folder')
            elif top in folders and top != f and top not in below:
                errors.append(f'{where}: #include "{inc}" reaches up from {f}/ to {top}/, which {f}/ does not link')

for e in errors:
    print(e)
print(f"layering: {len(folders)} folders, {len(errors)} violations")
sys.exit(1 if errors else 0)
