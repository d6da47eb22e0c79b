#!/usr/bin/env python3
"""The module graph of docs/architecture.md, checked on the sources.

Each module's .h and .cc files may include only the modules listed for it
below (its own included); the tests and the benchmarks may include any.
Prints each include that breaks the graph (file:line) and exits 1, or prints
the modules checked and exits 0.
    scripts/check-layering.py [SOURCE_DIR]
"""
import pathlib
import re
import sys

ALLOWED = {
    "core": {"core"},
    "world": {"core", "world"},
    "vehicle": {"core", "world", "vehicle"},
    "gnc": {"core", "world", "vehicle", "gnc"},
    "results": {"core", "results"},
    "sim": {"core", "world", "vehicle", "gnc", "results", "sim"},
    "campaigns": {"core", "world", "vehicle", "gnc", "results", "sim", "campaigns"},
    "cli": {"core", "world", "vehicle", "gnc", "results", "sim", "campaigns", "cli"},
    "test_support": {"core", "world", "vehicle", "gnc", "test_support"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/')


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    problems, files = [], 0
    for module, allowed in ALLOWED.items():
        for path in sorted((root / module).rglob("*")):
            if path.suffix not in (".h", ".cc") or "node_modules" in path.parts:
                continue
            files += 1
            for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                match = INCLUDE.match(line)
                if match and match.group(1) in ALLOWED and match.group(1) not in allowed:
                    problems.append(f"{path.relative_to(root)}:{number}: {module} may not include {match.group(1)}/"
                                    f" (allowed: {', '.join(sorted(allowed))})")
    for problem in problems:
        print(problem)
    if problems:
        print(f"layering: {len(problems)} include(s) break the module graph of docs/architecture.md")
        return 1
    print(f"layering: {files} files of {len(ALLOWED)} modules follow the module graph")
    return 0


if __name__ == "__main__":
    sys.exit(main())
