"""Struct sizes, alignments, field offsets and constants: the C compiler's
(tests/bindings/layout_dump, built by CMake) against ctypes', and the
library's emolip_*_size() functions against both.

Run by ctest with EMOLIP_LAYOUT_DUMP set to the built layout_dump program.
"""

import ctypes
import os
import subprocess
import unittest

import _setup  # noqa: F401  (the package from this tree)

from emolip import _ffi


def c_facts():
    prog = os.environ.get("EMOLIP_LAYOUT_DUMP")
    if not prog:
        raise unittest.SkipTest("set EMOLIP_LAYOUT_DUMP to the built tests/bindings/layout_dump")
    out = subprocess.run([prog], check=True, stdout=subprocess.PIPE).stdout.decode()
    facts = {}
    for line in out.splitlines():
        kind, rest = line.split(" ", 1)
        if kind == "offset":
            struct, field, value = rest.split(" ")
            facts[(kind, struct, field)] = int(value)
        else:
            name, value = rest.split(" ", 1)
            facts[(kind, name)] = value
    return facts


class LayoutTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.facts = c_facts()
        cls.structs = [v for v in vars(_ffi).values() if isinstance(v, type)
                       and issubclass(v, ctypes.Structure) and hasattr(v, "_fields_")]

    def test_every_struct_is_laid_out_as_in_c(self):
        self.assertGreaterEqual(len(self.structs), 4)
        for s in self.structs:
            name = s.__name__
            self.assertEqual(int(self.facts[("size", name)]), ctypes.sizeof(s), name)
            self.assertEqual(int(self.facts[("align", name)]), ctypes.alignment(s), name)
            for field, _type in s._fields_:
                self.assertEqual(self.facts[("offset", name, field)], getattr(s, field).offset,
                                 "%s.%s" % (name, field))
        c_structs = {k[1] for k in self.facts if k[0] == "size"}
        self.assertEqual(c_structs, {s.__name__ for s in self.structs})
        c_fields = {(k[1], k[2]) for k in self.facts if k[0] == "offset"}
        self.assertEqual(c_fields, {(s.__name__, f) for s in self.structs for f, _ in s._fields_})

    def test_every_constant_has_the_c_value(self):
        consts = {k[1]: v for k, v in self.facts.items() if k[0] == "const"}
        self.assertIn("EMOLIP_NFAPS", consts)
        for name, text in consts.items():
            ours = getattr(_ffi, name)
            if isinstance(ours, str):
                self.assertEqual(ours, text, name)
            elif isinstance(ours, float):
                self.assertEqual(ours, float(text), name)
            else:
                self.assertEqual(ours, int(text), name)
        ours = {n for n, v in vars(_ffi).items() if n.startswith("EMOLIP_")
                and isinstance(v, (int, float, str)) and not isinstance(v, type)}
        self.assertEqual(ours, set(consts))

    def test_the_library_agrees(self):
        lib = _ffi.load()
        for struct, fn in _ffi.SIZE_FUNCTIONS.items():
            self.assertEqual(getattr(lib, fn)(), ctypes.sizeof(struct), fn)
            self.assertEqual(getattr(lib, fn)(), int(self.facts[("size", struct.__name__)]))


if __name__ == "__main__":
    unittest.main()
