#!/usr/bin/env python3
"""check_exports.py: the shared library exports exactly the header's functions.

    check_exports.py [--nm NM] HEADER LIBRARY

Parses HEADER for every function declared `EMOLIP_API <type> <name>(`, lists
the dynamic symbols LIBRARY defines (`nm -D --defined-only`), and compares:
the functions of type T must be exactly the header's functions, and nothing
else (data, weak or indirect symbols) may be exported. A function declared
in the header without EMOLIP_API is an error too. Prints the missing and the
extra symbols; exits 0 when they agree, 1 when not, 2 on a usage error.
Standard library only.
"""

import argparse
import re
import subprocess
import sys

# Symbols the linker itself may define in a shared object's dynamic table.
LINKER_SYMBOLS = {"_init", "_fini", "_edata", "_end", "__bss_start"}


def strip_comments_and_preprocessor(text):
    """The header without comments, string literals' content and # lines."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r'"(?:[^"\\\n]|\\.)*"', '""', text)
    out = []
    continued = False
    for line in text.split("\n"):
        directive = continued or line.lstrip().startswith("#")
        continued = directive and line.rstrip().endswith("\\")
        out.append("" if directive else line)
    return "\n".join(out)


def header_functions(path):
    """(exported, unexported): names declared with and without EMOLIP_API."""
    with open(path, encoding="utf-8") as f:
        text = strip_comments_and_preprocessor(f.read())
    # The extern "C" block (its literal emptied above) is not a body to drop;
    # its closing brace, left unmatched, is ignored below.
    text = re.sub(r'\bextern\s*""\s*\{', " ", text)
    # Drop brace blocks: struct and enum bodies.
    flat = []
    depth = 0
    for ch in text:
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth = max(0, depth - 1)
        elif depth == 0:
            flat.append(ch)
    exported, unexported = [], []
    for decl in "".join(flat).split(";"):
        decl = " ".join(decl.split())
        if "(" not in decl or decl.startswith("typedef "):
            continue
        m = re.match(r"(.*?)\b([A-Za-z_]\w*)\s*\(", decl)
        if not m:
            continue
        prefix, name = m.group(1), m.group(2)
        if re.search(r"\bEMOLIP_API\b", prefix):
            exported.append(name)
        else:
            unexported.append(name)
    # The plain pattern of the brief, as a cross-check of the parser above.
    simple = set(re.findall(r"\bEMOLIP_API\s+[^;(]*?\b([A-Za-z_]\w*)\s*\(",
                            text))
    if simple != set(exported):
        sys.exit("check_exports.py: header parse disagrees with itself: %s"
                 % sorted(simple ^ set(exported)))
    return exported, unexported


def library_symbols(nm, library):
    """{name: type letter} of the library's defined dynamic symbols."""
    try:
        proc = subprocess.run([nm, "-D", "--defined-only", library],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True, check=False)
    except OSError as e:
        sys.exit("check_exports.py: cannot run %s: %s" % (nm, e))
    if proc.returncode != 0:
        sys.exit("check_exports.py: %s -D --defined-only %s failed:\n%s"
                 % (nm, library, proc.stderr))
    symbols = {}
    for line in proc.stdout.splitlines():
        fields = line.split()
        if len(fields) < 2:
            continue
        kind, name = fields[-2], fields[-1]
        name = name.split("@")[0]  # drop symbol versions
        if kind == "A" or name in LINKER_SYMBOLS:
            continue
        symbols[name] = kind
    return symbols


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--nm", default="nm", help="the nm program (default nm)")
    ap.add_argument("header")
    ap.add_argument("library")
    args = ap.parse_args()

    exported, unexported = header_functions(args.header)
    if not exported:
        sys.exit("check_exports.py: no EMOLIP_API function in %s" % args.header)
    dups = sorted({n for n in exported if exported.count(n) > 1})
    declared = set(exported)
    symbols = library_symbols(args.nm, args.library)
    functions = {n for n, k in symbols.items() if k == "T"}
    others = {n: k for n, k in symbols.items() if k != "T"}

    missing = sorted(declared - functions)
    extra = sorted(functions - declared)
    print("header %s: %d EMOLIP_API functions" % (args.header, len(declared)))
    print("library %s: %d exported functions (T), %d other exported symbols"
          % (args.library, len(functions), len(others)))
    failed = False
    if dups:
        failed = True
        print("\ndeclared more than once in the header (%d):" % len(dups))
        for n in dups:
            print("  " + n)
    if unexported:
        failed = True
        print("\ndeclared in the header without EMOLIP_API (%d):"
              % len(unexported))
        for n in unexported:
            print("  " + n)
    if missing:
        failed = True
        print("\nmissing: declared with EMOLIP_API but not exported (%d):"
              % len(missing))
        for n in missing:
            kind = symbols.get(n)
            print("  " + n + (" (exported as %s, not T)" % kind if kind else ""))
    if extra:
        failed = True
        print("\nextra: exported but not declared in the header (%d):"
              % len(extra))
        for n in extra:
            print("  " + n)
    stray = sorted(n for n in others if n not in declared)
    if stray:
        failed = True
        print("\nextra: exported non-function symbols (%d):" % len(stray))
        for n in stray:
            print("  %s (%s)" % (n, others[n]))
    if failed:
        print("\nFAILED: the exports differ from the header")
        return 1
    print("ok: the exports are exactly the header's functions")
    return 0


if __name__ == "__main__":
    sys.exit(main())
