#!/usr/bin/env python3
"""Checks every #include of the library against the allowed module arrows.

The table of allowed arrows is the ```arrows block of docs/architecture.md: one line per module
folder, `module: what it may include`, where an entry is another module folder, one header of a
module (`planner/exploration_planner.hpp`), or a third-party include root (`opencv2`, `nlohmann`).
A module may always include itself and the standard library. Files of src/<module>/ and
include/gvdtg/<module>/ belong to <module>; apps/, ros/, bench/, tools/, tests/ and fuzz/ are
above every module and not checked.

Usage: scripts/check-module-arrows.py [--table docs/architecture.md] [--root .]
Exit: 0 when every include is allowed, 1 listing each one that is not (file:line), 2 on bad input.
"""
import argparse
import pathlib
import re
import subprocess
import sys

SYSTEM = {"sys", "bits"}  # C library headers in folders
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')


def parse_table(path):
    text = path.read_text(encoding="utf-8")
    m = re.search(r"^```arrows\n(.*?)^```", text, re.M | re.S)
    if not m:
        raise ValueError(f"{path}: no ```arrows block (the table of allowed module arrows)")
    table = {}
    for n, line in enumerate(m.group(1).splitlines(), start=text[: m.start(1)].count("\n") + 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        if ":" not in line:
            raise ValueError(f"{path}:{n}: expected 'module: allowed ...', got '{line}'")
        module, allowed = line.split(":", 1)
        module = module.strip()
        if module in table:
            raise ValueError(f"{path}:{n}: module '{module}' listed twice")
        table[module] = set(allowed.split())
    return table


def module_of(rel):
    parts = rel.parts
    if parts[:2] == ("include", "gvdtg") and len(parts) > 3:
        return parts[2]
    if parts[0] == "src" and len(parts) > 2:
        return parts[1]
    return None


def target_of(include, modules):
    """(module or third-party root, header path inside the module) of an include, or None for the
    standard library and headers without a folder."""
    parts = include.split("/")
    if parts[0] == "gvdtg" and len(parts) > 2:
        return parts[1], "/".join(parts[1:])
    if parts[0] in modules and len(parts) > 1:  # a module's private header: "io/internal/x.hpp"
        return parts[0], include
    if len(parts) > 1:
        return parts[0], include
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--table", default="docs/architecture.md")
    ap.add_argument("--root", default=".")
    args = ap.parse_args()
    root = pathlib.Path(args.root)
    try:
        table = parse_table(root / args.table)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    files = subprocess.run(["git", "-C", str(root), "ls-files", "src", "include"], check=True,
                           capture_output=True, text=True).stdout.split()
    bad, checked = [], 0
    for f in files:
        rel = pathlib.Path(f)
        if rel.suffix not in (".hpp", ".cpp", ".h"):
            continue
        module = module_of(rel)
        if module is None:
            continue
        if module not in table:
            bad.append(f"{f}: module '{module}' is not in the arrows table of {args.table}")
            continue
        allowed = table[module]
        for n, line in enumerate((root / rel).read_text(encoding="utf-8").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            checked += 1
            t = target_of(m.group(1), table)
            if t is None or t[0] == module or t[0] in SYSTEM:
                continue
            if t[0] in allowed or t[1] in allowed:
                continue
            bad.append(f"{f}:{n}: {module} may not include <{m.group(1)}>")
    for b in bad:
        print(b)
    if bad:
        print(f"check-module-arrows: {len(bad)} include(s) against the table in {args.table}", file=sys.stderr)
        return 1
    print(f"check-module-arrows: {checked} includes in {len(files)} files follow {args.table}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
