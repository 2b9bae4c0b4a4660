#!/usr/bin/env python3
"""Refuses #include lines that cross the module layering of cmake/layers.txt (DESIGN.md section 2).

A file in module M may include "hitmap/X/..." only when X is M or is listed as allowed for M. The
modules' folders are src/<module>/ and, at the top level, state_spaces/, planners/, experiments/navigation/ and
experiments/bench/. Exit 1 with one
line per violation (file:line: what), 0 when clean.
"""
import pathlib
import re
import sys


def main(root: pathlib.Path) -> int:
    allowed = {}
    for line in (root / "cmake" / "layers.txt").read_text().splitlines():
        m = re.match(r"^([a-z_]+):(.*)$", line)
        if m:
            allowed[m.group(1)] = set(m.group(2).split())
    folders = {name: root / "src" / name for name in allowed}
    folders["state_spaces"] = root / "state_spaces"
    folders["planners"] = root / "planners"
    folders["navigation"] = root / "experiments" / "navigation"
    folders["bench"] = root / "experiments" / "bench"

    include = re.compile(r'^\s*#\s*include\s*[<"]hitmap/([a-z_]+)/')
    problems = []
    checked = 0
    for module, folder in folders.items():
        if not folder.is_dir():
            continue
        for path in sorted(folder.rglob("*")):
            if path.suffix not in (".h", ".hpp", ".cpp", ".cc"):
                continue
            checked += 1
            for number, text in enumerate(path.read_text(errors="replace").splitlines(), 1):
                m = include.match(text)
                if not m:
                    continue
                target = m.group(1)
                if target != module and target not in allowed[module]:
                    problems.append(f"{path.relative_to(root)}:{number}: module '{module}' includes "
                                    f"'{target}', not allowed by cmake/layers.txt")
    for p in problems:
        print(p)
    print(f"checked {checked} files, {len(problems)} layering violations")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()))
