#!/usr/bin/env python3
"""check_versions.py: the bindings and the packaging files carry the version.

    check_versions.py --header HEADER --cmake-version X.Y.Z --source-dir DIR
                      [--pkg-config FILE]

The C side (the header's macros, the runtime functions, CMake's
project(VERSION)) is test_version.c's. This script checks, against the header's
EMOLIP_VERSION_STRING and CMake's version, each of these that exists:
  bindings/rust/Cargo.toml           [package] version
  bindings/python/pyproject.toml     [project] version (a dynamic version is
                                     read from the package's __version__)
  bindings/python/emolip/__init__.py __version__ = "..." (if it sets one)
  the generated emolip.pc            Version:
Absent files are skipped; if none exists the test is skipped (exit 77).
Standard library only (tomllib when the Python has it, else a small reader).
"""

import argparse
import os
import re
import sys

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

SKIP = 77


def read_toml(path):
    """The TOML file as dicts, with a fallback for tables of key = "string"."""
    with open(path, "rb") as f:
        data = f.read()
    if tomllib is not None:
        return tomllib.loads(data.decode("utf-8"))
    root, table = {}, None
    table = root
    for line in data.decode("utf-8").splitlines():
        line = line.split("#", 1)[0].strip()
        m = re.match(r"^\[([^\[\]]+)\]$", line)
        if m:
            table = root
            for part in m.group(1).strip().split("."):
                table = table.setdefault(part.strip().strip('"'), {})
            continue
        m = re.match(r'^([A-Za-z0-9_.-]+)\s*=\s*"([^"]*)"$', line)
        if m:
            table[m.group(1)] = m.group(2)
        elif re.match(r"^dynamic\s*=", line):
            table["dynamic"] = re.findall(r'"([^"]*)"', line)
    return root


def python_dunder_version(path):
    """The literal of `__version__ = "..."` in a Python file, or None."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError:
        return None
    m = re.search(r"^__version__\s*=\s*['\"]([^'\"]+)['\"]", text, re.M)
    return m.group(1) if m else None


def header_version(path):
    with open(path, encoding="utf-8") as f:
        text = f.read()
    m = re.search(r'^#define\s+EMOLIP_VERSION_STRING\s+"([^"]+)"', text, re.M)
    if not m:
        sys.exit("check_versions.py: no EMOLIP_VERSION_STRING in %s" % path)
    return m.group(1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--header", required=True)
    ap.add_argument("--cmake-version", required=True)
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--pkg-config")
    args = ap.parse_args()

    want = header_version(args.header)
    print("header EMOLIP_VERSION_STRING %s, CMake project(VERSION) %s"
          % (want, args.cmake_version))
    failed = []
    checked = 0

    def check(what, got):
        nonlocal checked
        checked += 1
        ok = got == want and got == args.cmake_version
        print("  %-48s %-10s %s" % (what, got, "ok" if ok else "DIFFERS"))
        if not ok:
            failed.append(what)

    def skip(what, why):
        print("  %-48s %-10s %s" % (what, "-", why))

    src = args.source_dir
    cargo = os.path.join(src, "bindings", "rust", "Cargo.toml")
    if os.path.exists(cargo):
        pkg = read_toml(cargo).get("package", {})
        v = pkg.get("version")
        if isinstance(v, str):
            check("bindings/rust/Cargo.toml [package] version", v)
        else:
            check("bindings/rust/Cargo.toml [package] version",
                  "(no literal version)")
    else:
        skip("bindings/rust/Cargo.toml", "absent: skipped")

    pydir = os.path.join(src, "bindings", "python")
    pyproject = os.path.join(pydir, "pyproject.toml")
    init = os.path.join(pydir, "emolip", "__init__.py")
    dunder = python_dunder_version(init)
    if os.path.exists(pyproject):
        project = read_toml(pyproject).get("project", {})
        v = project.get("version")
        if isinstance(v, str):
            check("bindings/python/pyproject.toml [project] version", v)
        elif "version" in project.get("dynamic", []):
            if dunder is None:
                check("bindings/python/pyproject.toml (dynamic version)",
                      "(no __version__ literal)")
            # else: checked through __init__.py below
        else:
            check("bindings/python/pyproject.toml [project] version",
                  "(none)")
    else:
        skip("bindings/python/pyproject.toml", "absent: skipped")
    if dunder is not None:
        check("bindings/python/emolip/__init__.py __version__", dunder)

    if args.pkg_config:
        if os.path.exists(args.pkg_config):
            with open(args.pkg_config, encoding="utf-8") as f:
                m = re.search(r"^Version:\s*(\S+)", f.read(), re.M)
            check("emolip.pc Version:", m.group(1) if m else "(none)")
        else:
            skip(args.pkg_config, "absent: skipped")

    if failed:
        print("FAILED: %d version(s) differ from %s: %s"
              % (len(failed), want, ", ".join(failed)))
        return 1
    if checked == 0:
        print("nothing to check: skipped")
        return SKIP
    print("ok: %d version(s) agree with %s" % (checked, want))
    return 0


if __name__ == "__main__":
    sys.exit(main())
