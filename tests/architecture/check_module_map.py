#!/usr/bin/env python3
"""Checks that the developer guide's module map lists every header under geometry/ exactly once,
under its own stage, and names no header that does not exist.

The map is the part of docs/developer_guide.md between "## Module map" and the next "## "
heading; a header counts as listed where it appears as `geometry/<stage>/.../<name>.h` in a
table row, and its stage is the last "**<stage>**" paragraph above that row.
Usage: check_module_map.py SOURCE_DIR. Prints one line per problem; exit 1 if any.
"""
import os
import re
import sys

GUIDE = "docs/developer_guide.md"
PATH = re.compile(r"`(geometry/[A-Za-z0-9_/]+\.h)`")
STAGE = re.compile(r"^\*\*([a-z]+)\*\*")


def listed_headers(text):
    """(header, stage paragraph) pairs of the module map's table rows, in order."""
    start = text.find("## Module map")
    if start < 0:
        return None
    end = text.find("\n## ", start + 1)
    stage = None
    pairs = []
    for line in text[start:end if end >= 0 else len(text)].splitlines():
        m = STAGE.match(line)
        if m:
            stage = m.group(1)
        elif line.startswith("|") and stage is not None:
            pairs += [(h, stage) for h in PATH.findall(line.split("|")[1])]
        elif line.startswith("### "):
            stage = None
    return pairs


def main(root):
    text = open(os.path.join(root, GUIDE), encoding="utf-8").read()
    pairs = listed_headers(text)
    if pairs is None:
        print(f"{GUIDE}: no '## Module map' section")
        return 1
    headers = set()
    for dirpath, _, files in os.walk(os.path.join(root, "geometry")):
        for name in files:
            if name.endswith(".h"):
                headers.add(os.path.relpath(os.path.join(dirpath, name), root).replace(os.sep, "/"))
    problems = []
    seen = {}
    for header, stage in pairs:
        seen[header] = seen.get(header, 0) + 1
        if header not in headers:
            problems.append(f"{GUIDE}: module map lists {header}, which does not exist")
        elif header.split("/")[1] != stage:
            problems.append(f"{GUIDE}: module map lists {header} under stage '{stage}'")
    for header in sorted(headers):
        if header not in seen:
            problems.append(f"{GUIDE}: module map does not list {header}")
        elif seen[header] > 1:
            problems.append(f"{GUIDE}: module map lists {header} {seen[header]} times")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
