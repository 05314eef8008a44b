"""tools/gen_bindings.py: up to date with the header, and loud about what it
cannot map (each case names the declaration)."""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from _setup import ROOT

GEN = os.path.join(ROOT, "tools", "gen_bindings.py")
CLANG = os.environ.get("CLANG") or shutil.which("clang")

UNMAPPABLE = [
    ("typedef union emolip_u { int a; } emolip_u;", "union emolip_u"),
    ("EMOLIP_API int emolip_cb(void (*f)(int));", "emolip_cb"),
    ("EMOLIP_API int emolip_bad(emolip_lip l);", "emolip_bad"),
    ("int emolip_noapi(void);", "emolip_noapi"),
    ("#define EMOLIP_FOO foo", "EMOLIP_FOO"),
    ("#define EMOLIP_F(x) x", "EMOLIP_F"),
    ("EMOLIP_API int emolip_va(int a, ...);", "emolip_va"),
    ("EMOLIP_API long double emolip_ld(void);", "emolip_ld"),
    ("typedef struct emolip_bf { int a : 3; } emolip_bf;", "emolip_bf"),
    ("typedef struct emolip_nest { emolip_lookup l; } emolip_nest;", "emolip_nest"),
    ("typedef struct emolip_fp { int (*cb)(void); } emolip_fp;", "emolip_fp"),
    ("typedef struct emolip_v { volatile int a; } emolip_v;", "emolip_v"),
    ("EMOLIP_API emolip_lookup emolip_byval(void);", "emolip_byval"),
    ("EMOLIP_API int emolip_g;", "emolip_g"),
    ("typedef int emolip_int;", "emolip_int"),
]


def run(*args):
    return subprocess.run([sys.executable, GEN] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, universal_newlines=True)


@unittest.skipUnless(CLANG, "clang is not installed")
class GeneratorTest(unittest.TestCase):
    def test_committed_output_is_up_to_date(self):
        proc = run("--check")
        self.assertEqual(proc.returncode, 0, proc.stderr)

    def test_unmappable_declarations_fail_loudly(self):
        with open(os.path.join(ROOT, "include", "emolip.h"), encoding="utf-8") as f:
            header = f.read()
        at = header.rindex("#ifdef __cplusplus")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "emolip.h")
            for decl, name in UNMAPPABLE:
                with self.subTest(decl=decl):
                    with open(path, "w", encoding="utf-8") as f:
                        f.write(header[:at] + decl + "\n" + header[at:])
                    proc = run("--check", "--header", path)
                    self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
                    self.assertIn("gen_bindings: error:", proc.stderr)
                    self.assertIn(name, proc.stderr)

    def test_a_new_function_is_a_difference(self):
        with open(os.path.join(ROOT, "include", "emolip.h"), encoding="utf-8") as f:
            header = f.read()
        at = header.rindex("#ifdef __cplusplus")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "emolip.h")
            with open(path, "w", encoding="utf-8") as f:
                f.write(header[:at] + "EMOLIP_API int emolip_new_thing(const char *const *names,"
                        " unsigned u, void *p);\n" + header[at:])
            proc = run("--check", "--header", path)
        self.assertEqual(proc.returncode, 1)
        self.assertIn("emolip_new_thing", proc.stderr)
        self.assertIn("*const *const c_char", proc.stderr)


if __name__ == "__main__":
    unittest.main()
