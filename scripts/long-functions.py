#!/usr/bin/env python3
"""Lists functions in src/ longer than a limit (default 150 lines), tests modules aside.

A function runs from its `fn` line to the line where its braces close. Lines inside
`#[cfg(test)] mod tests` are skipped. Usage: scripts/long-functions.py [LIMIT] [DIR]
"""
import re
import sys
from pathlib import Path

limit = int(sys.argv[1]) if len(sys.argv) > 1 else 150
root = Path(sys.argv[2] if len(sys.argv) > 2 else "src")
fn_re = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?(extern\s+\"C\"\s+)?fn\s+(\w+)")
found = 0
for path in sorted(root.rglob("*.rs")):
    lines = path.read_text().splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.strip().startswith("#[cfg(test)]"):
            break  # the tests module runs to the end of the file here
        m = fn_re.match(line)
        if m:
            depth, started, j = 0, False, i
            while j < len(lines):
                code = re.sub(r"//.*", "", lines[j])
                code = re.sub(r'"(\\.|[^"\\])*"', '""', code)
                code = re.sub(r"'(\\.|[^'\\])'", "''", code)
                depth += code.count("{") - code.count("}")
                if "{" in code:
                    started = True
                if started and depth <= 0:
                    break
                if not started and code.rstrip().endswith(";"):
                    break
                j += 1
            n = j - i + 1
            if n > limit:
                found += 1
                print(f"{path}:{i + 1}: fn {m.group(7)} is {n} lines")
            i = j + 1 if started else i + 1
            continue
        i += 1
sys.exit(1 if found else 0)
