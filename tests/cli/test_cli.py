#!/usr/bin/env python3
"""Tests of the emolip command-line program.

Usage: test_cli.py EMOLIP_BINARY [core|festival] [unittest arguments...]

The binary may also come from $EMOLIP_CLI. "core" runs every test but the
Festival ones, "festival" only those (they skip when festival is not on
PATH); without either, everything runs. The data directory is
$EMOLIP_DATA_DIR, else the source tree holding this file.

The .fap checks use a reader written here from the rules of the format, not
the program's writer: 68 mask flags, a one-token name, integer fps and
values, frames numbered from 0 and contiguous, nframes exact, FAP 1 and 2
never masked.
"""

import csv
import io
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
import wave
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
BINARY = None  # set in main()
SVG = "{http://www.w3.org/2000/svg}"

MOSTRA = [("#", 300.0), ("m", 63.2), ("o1", 98.2), ("s", 78.6), ("t", 83.7),
          ("r", 36.9), ("a", 71.8), ("#", 400.0)]
MOSTRA_FILES = ["mostra.segs", "mostra.lab", "mostra-htk.lab", "mostra.pho",
                "mostra.tsv", "mostra.TextGrid", "mostra-short.TextGrid"]
LIPS = ["ULH", "LLH", "JAW", "LW", "UP", "LP", "LC"]


def data_dir():
    return os.environ.get("EMOLIP_DATA_DIR") or SOURCE


def run(args, stdin=None, env=None, cwd=None):
    """Runs the program; returns (status, stdout bytes, stderr text)."""
    full_env = dict(os.environ)
    full_env.setdefault("EMOLIP_DATA_DIR", data_dir())
    if env:
        full_env.update(env)
    p = subprocess.run([BINARY] + list(args), input=stdin,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       env=full_env, cwd=cwd, timeout=120)
    return p.returncode, p.stdout, p.stderr.decode("utf-8", "replace")


def case(name):
    return os.path.join(HERE, name)


def header_version():
    with open(os.path.join(SOURCE, "include", "emolip.h")) as f:
        m = re.search(r'#define EMOLIP_VERSION_STRING "([^"]+)"', f.read())
    return m.group(1)


# ---- an independent .fap reader ----

class FapError(Exception):
    pass


def read_fap(text):
    """Parses an ASCII .fap 2.1 file and checks it against what players
    require. Returns (name, fps, frames), frames a list of {fap: value}."""
    if isinstance(text, bytes):
        text = text.decode("ascii")
    lines = [l.rstrip("\r") for l in text.split("\n")]
    if lines and lines[-1] == "":
        lines.pop()
    lines = [l for l in lines if not l.startswith("#")]
    if not lines:
        raise FapError("empty file")
    head = lines[0].split(" ")
    if len(head) != 4 or head[0] != "2.1":
        raise FapError("header is not '2.1 NAME FPS NFRAMES': %r" % lines[0])
    name, fps_text, n_text = head[1:]
    if not re.fullmatch(r"[A-Za-z0-9._-]+", name):
        raise FapError("name %r is not one token" % name)
    if not re.fullmatch(r"[0-9]+", fps_text) or not 1 <= int(fps_text) <= 1000:
        raise FapError("fps %r is not an integer from 1 to 1000" % fps_text)
    if not re.fullmatch(r"[0-9]+", n_text):
        raise FapError("nframes %r is not an integer" % n_text)
    nframes = int(n_text)
    body = lines[1:]
    if len(body) != 2 * nframes:
        raise FapError("header says %d frames, file has %d lines of frames"
                       % (nframes, len(body)))
    frames = []
    for i in range(nframes):
        mask = body[2 * i].split(" ")
        if len(mask) != 68 or any(m not in ("0", "1") for m in mask):
            raise FapError("frame %d: mask is not 68 flags" % i)
        if mask[0] != "0" or mask[1] != "0":
            raise FapError("frame %d: FAP 1 or 2 masked" % i)
        values = body[2 * i + 1].split(" ")
        if not all(re.fullmatch(r"-?[0-9]+", v) for v in values):
            raise FapError("frame %d: values are not integers" % i)
        if int(values[0]) != i:
            raise FapError("frame numbered %s, expected %d" % (values[0], i))
        masked = [k + 1 for k, m in enumerate(mask) if m == "1"]
        if len(values) - 1 != len(masked):
            raise FapError("frame %d: %d values for %d masked FAPs"
                           % (i, len(values) - 1, len(masked)))
        frames.append(dict(zip(masked, (int(v) for v in values[1:]))))
    return name, int(fps_text), frames


class Base(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="emolip-test-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.tmp, name)

    def write(self, name, content, mode="w", encoding="utf-8"):
        p = self.path(name)
        if "b" in mode:
            with open(p, mode) as f:
                f.write(content)
        else:
            with open(p, mode, encoding=encoding, newline="") as f:
                f.write(content)
        return p

    def ok(self, args, stdin=None, env=None):
        status, out, err = run(args, stdin, env)
        self.assertEqual(status, 0, "emolip %s failed:\n%s" % (args, err))
        return out, err

    def fails(self, args, status=2, stdin=None, env=None):
        got, out, err = run(args, stdin, env)
        self.assertEqual(got, status, "emolip %s: status %d, stderr:\n%s"
                         % (args, got, err))
        return err


# ---- the program ----

class ProgramTests(Base):
    def test_version_matches_header(self):
        out, _ = self.ok(["--version"])
        first = out.decode().splitlines()[0]
        self.assertEqual(first, "emolip " + header_version())

    def test_help(self):
        out, _ = self.ok(["--help"])
        for command in ("say", "synth", "plot", "info", "check"):
            self.assertIn(command, out.decode())

    def test_command_help(self):
        for command in ("say", "synth", "plot", "info", "check"):
            out, _ = self.ok([command, "--help"])
            text = out.decode()
            self.assertTrue(text.startswith("Usage: emolip " + command), text)
            self.assertIn("--help", text)
        out, _ = self.ok(["synth", "--help"])
        for opt in ("--db", "--lang", "--emotion", "--tension",
                    "--articulation", "--rate", "--fps", "--fapu", "--format",
                    "--no-coarticulation", "--name", "--in-format", "--tier"):
            self.assertIn(opt, out.decode())
        out, _ = self.ok(["help", "plot"])
        self.assertIn("--compare", out.decode())

    def test_usage_errors(self):
        self.assertIn("Usage", self.fails([]))
        self.assertIn("'frobnicate' is not a command", self.fails(["frobnicate"]))
        err = self.fails(["synth", "--no-such-option", case("mostra.tsv")])
        self.assertIn("emolip: unknown option '--no-such-option'", err)
        self.assertIn("needs a value", self.fails(["synth", "--fps"]))
        self.assertIn("--fps", self.fails(["synth", "--fps", "0",
                                           case("mostra.tsv")]))
        self.assertIn("--fps", self.fails(["synth", "--fps", "12.5",
                                           case("mostra.tsv")]))
        self.assertIn("--tension", self.fails(["synth", "--tension", "huge",
                                               case("mostra.tsv")]))
        self.assertIn("--tension", self.fails(["synth", "--tension", "1.5",
                                               case("mostra.tsv")]))
        self.assertIn("--rate", self.fails(["synth", "--rate", "fast",
                                            case("mostra.tsv")]))
        self.assertIn("--fapu", self.fails(["synth", "--fapu", "30,50",
                                            case("mostra.tsv")]))
        self.assertIn("--format", self.fails(["synth", "--format", "xml",
                                              case("mostra.tsv")]))
        self.assertIn("not an option of this command",
                      self.fails(["info", "--wav", "x.wav"]))
        self.assertIn("no input file", self.fails(["synth"]))

    def test_option_forms(self):
        a, _ = self.ok(["synth", "--fps=50", "-o", "-", case("mostra.tsv")])
        b, _ = self.ok(["synth", "--fps", "50", case("mostra.tsv")])
        self.assertEqual(a, b)
        c, _ = self.ok(["synth", "--fps", "50", "--", case("mostra.tsv")])
        self.assertEqual(a, c)


# ---- input formats ----

class InputFormatTests(Base):
    def synth(self, *args, stdin=None):
        out, _ = self.ok(["synth"] + list(args), stdin=stdin)
        return out

    def test_all_formats_give_the_same_frames(self):
        reference = self.synth(case("mostra.segs"))
        read_fap(reference)
        for name in MOSTRA_FILES[1:]:
            with self.subTest(file=name):
                self.assertEqual(self.synth(case(name)), reference)

    def test_round_trip_csv_and_json(self):
        for fmt in ("csv", "json", "targets"):
            reference = self.synth("--format", fmt, case("mostra.segs"))
            for name in MOSTRA_FILES[1:]:
                with self.subTest(file=name, format=fmt):
                    self.assertEqual(
                        self.synth("--format", fmt, case(name)), reference)

    def test_generated_formats_match(self):
        """Files written from the phoneme list in each format agree too."""
        end, segs, lab, pho, tsv = 0.0, ["#"], [], [], []
        for sym, ms in MOSTRA:
            start, end = end, end + ms / 1000.0
            segs.append("%.4f 100 %s" % (end, sym))
            lab.append("%.4f %.4f %s" % (start, end, sym))
            pho.append("%s %g" % ("_" if sym == "#" else sym, ms))
            tsv.append("%s\t%g" % (sym, ms))
        files = [self.write("gen.segs", "\n".join(segs) + "\n"),
                 self.write("gen.lab", "\n".join(lab) + "\n"),
                 self.write("gen.pho", "\n".join(pho) + "\n"),
                 self.write("gen.tsv", "\n".join(tsv) + "\n")]
        reference = self.synth(case("mostra.segs"))
        for f in files:
            with self.subTest(file=os.path.basename(f)):
                self.assertEqual(self.synth(f), reference)

    def test_line_endings_bom_and_utf16(self):
        reference = self.synth(case("mostra.TextGrid"))
        with open(case("mostra.TextGrid"), encoding="utf-8") as f:
            text = f.read()
        crlf = self.write("crlf.TextGrid", text.replace("\n", "\r\n"))
        bom = self.write("bom.TextGrid", "\ufeff" + text)
        utf16 = self.write("utf16.TextGrid", text, encoding="utf-16")
        for f in (crlf, bom, utf16):
            with self.subTest(file=os.path.basename(f)):
                self.assertEqual(self.synth(f), reference)
        with open(case("mostra.segs")) as f:
            segs = f.read()
        self.assertEqual(self.synth(self.write("crlf.segs",
                                               segs.replace("\n", "\r\n"))),
                         self.synth(case("mostra.segs")))

    def test_standard_input(self):
        reference = self.synth(case("mostra.tsv"))
        with open(case("mostra.tsv"), "rb") as f:
            data = f.read()
        self.assertEqual(self.synth("--in-format", "tsv", "-", stdin=data),
                         reference)
        # A TextGrid and Festival segments are recognised by their contents.
        for name in ("mostra.TextGrid", "mostra.segs"):
            with open(case(name), "rb") as f:
                self.assertEqual(self.synth("-", stdin=f.read()), reference)
        # TSV too, with or without its header line
        self.assertEqual(self.synth("-", stdin=data), reference)
        self.assertEqual(self.synth("-", stdin=b"m\t60\n"),
                         self.synth("--in-format", "tsv", "-", stdin=b"m\t60\n"))
        # what cannot be told says so, and how to say it
        err = self.fails(["synth", "-"], stdin=b"hello world\n")
        self.assertIn("cannot tell the input format", err)
        self.assertIn("--in-format", err)

    def test_in_format_overrides_extension(self):
        p = self.path("mostra.txt")
        shutil.copy(case("mostra.pho"), p)
        # an extension that says nothing: the contents are MBROLA's
        self.assertEqual(self.synth(p), self.synth(case("mostra.pho")))
        self.assertEqual(self.synth("--in-format", "pho", p),
                         self.synth(case("mostra.pho")))
        # labels saved as Festival segments, read as them: a hint to the truth
        q = self.path("htk.segs")
        shutil.copy(case("mostra-htk.lab"), q)
        err = self.fails(["synth", q])
        self.assertIn("would last 3000000 s", err)
        self.assertIn("hint: %s looks like HTK or MOCHA labels" % q, err)
        self.assertIn("--in-format lab", err)
        self.assertEqual(self.synth("--in-format", "lab", q), self.synth(case("mostra-htk.lab")))

    def test_what_is_not_phonemes_says_what_it_is(self):
        fap = self.path("m.fap")
        self.ok(["synth", "-o", fap, case("mostra.segs")])
        err = self.fails(["synth", fap])
        self.assertIn("an MPEG-4 .fap animation, not phonemes", err)
        self.assertIn("hint: render draws it", err)
        err = self.fails(["synth", os.path.join(SOURCE, "lang_tables", "it.tsv")])
        self.assertIn("an emolip data file (emolip-lang)", err)
        self.assertIn("--lang FILE", err)
        curves = self.write("c.csv", "time,ULH,LLH\n0,0,0\n0.01,0.1,0.1\n")
        self.assertIn("measured curves", self.fails(["synth", curves]))
        self.assertIn("empty: no phonemes", self.fails(["synth", "-"], stdin=b"\n \n"))
        wav = self.write("a.wav", b"RIFF\x24\0\0\0WAVEfmt ", mode="wb")
        self.assertIn("audio (WAV)", self.fails(["synth", wav]))

    def test_gaps_in_labels_are_silence(self):
        gap = self.write("gap.lab", "0.3000 0.3632 m\n0.3632 0.4614 o1\n"
                         "0.5000 0.5400 s\n")
        tsv = self.write("gap.tsv", "#\t300\nm\t63.2\no1\t98.2\n#\t38.6\n"
                         "s\t40\n")
        self.assertEqual(self.synth(gap), self.synth(tsv))

    def test_textgrid_tier_choice(self):
        words = self.synth("--tier", "words", case("mostra.TextGrid"))
        self.assertNotEqual(words, self.synth(case("mostra.TextGrid")))
        self.assertEqual(self.synth("--tier", "phones", case("mostra.TextGrid")),
                         self.synth(case("mostra.TextGrid")))
        err = self.fails(["synth", "--tier", "nope", case("mostra.TextGrid")])
        self.assertIn("no tier named 'nope'", err)
        self.assertIn("'phones'", err)
        # Without a phone-like name, the last interval tier is taken.
        with open(case("mostra.TextGrid")) as f:
            renamed = f.read().replace('"phones"', '"tier2"')
        self.assertEqual(self.synth(self.write("renamed.TextGrid", renamed)),
                         self.synth(case("mostra.TextGrid")))


class MalformedInputTests(Base):
    """Each malformed input is rejected with its line number and exit 2."""

    CASES = [
        ("segs", "#\n0.3000 100 #\n0.2000 100 m\n", 3),
        ("segs", "#\n0.3000\n", 2),
        ("segs", "#\n0.3000 100 # extra\n", 2),
        ("segs", "#\nabc 100 m\n", 2),
        ("segs", "#\n0.3 1x0 m\n", 2),
        ("segs", "separator ;\nnfields 1\n0.3000 100 m\n", 1),
        ("segs", "#\n0.3000 100 mmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmmm\n", 2),
        ("lab", "0 0.3 #\n0.2 0.5 a\n", 2),
        ("lab", "0 0.3 #\n0.3 0.2 a\n", 2),
        ("lab", "0 0.3 #\n0.3 a\n", 2),
        ("lab", "0 0.3 #\n\n0.3 x a\n", 3),
        ("lab", "#!MLF!#\n", 1),
        ("pho", "_ 300\na 100 50\n", 2),
        ("pho", "_ 300\na\n", 2),
        ("pho", "; comment\n_ fast\n", 2),
        ("pho", "_ 300\na 100 150 120\n", 2),
        ("pho", "_ 300\na 100 50 -3\n", 2),
        ("pho", "_ -300\n", 1),
        ("tsv", "a\t100\nb\t-5\n", 2),
        ("tsv", "a\t100\nb\t100\tx\n", 2),
        ("tsv", "a\t100\nb\n", 2),
        ("tsv", "# comment\na\tlong\n", 2),
        ("TextGrid", 'File type = "ooTextFile"\nObject class = "Sound"\n', 2),
        ("TextGrid", 'File type = "ooTextFile"\nObject class = "TextGrid"\n'
         "xmin = 0\nxmax = 1\ntiers? <exists>\nsize = 1\nitem []:\n"
         '  item [1]:\n    class = "IntervalTier"\n    name = "phones"\n'
         "    xmin = 0\n    xmax = 1\n    intervals: size = 2\n"
         '    intervals [1]:\n      xmin = 0\n      xmax = 0.5\n'
         '      text = "a"\n', 17),
        ("TextGrid", 'File type = "ooTextFile"\nObject class = "TextGrid"\n'
         '0\n1\n<exists>\n1\n"IntervalTier"\n"phones"\n0\n1\n2\n'
         '0\n0.6\n"a"\n0.5\n1\n"m"\n', 15),
        ("TextGrid", 'File type = "ooTextFile"\nObject class = "TextGrid"\n'
         '0\n1\n<exists>\n1\n"IntervalTier"\n"phones"\n0\n1\n1\n'
         '0\n1\n"a b"\n', 14),
        ("TextGrid", 'File type = "ooTextFile"\nObject class = "TextGrid"\n'
         '0\n1\n<exists>\n1\n"IntervalTier"\n"phones"\n0\n1\n1\n'
         '0\n1\n"never closed\n', 14),
        ("TextGrid", 'File type = "ooTextFile"\nObject class = "TextGrid"\n'
         '0\n1\n<exists>\n1\n"IntervalTier"\n"phones"\n0\n1\n1.5\n', 11),
    ]

    def test_malformed_inputs(self):
        for i, (ext, content, line) in enumerate(self.CASES):
            name = "bad%d.%s" % (i, ext)
            p = self.write(name, content)
            with self.subTest(case=i, ext=ext):
                status, out, err = run(["synth", p])
                self.assertEqual(status, 2, err)
                self.assertRegex(err, r"^emolip: %s:%d: \S" %
                                 (re.escape(p), line))
                self.assertEqual(out, b"")

    def test_binary_and_empty_inputs(self):
        p = self.write("nul.tsv", b"a\t100\n\x00\x01\n", mode="wb")
        self.assertIn("%s:2: NUL byte" % p, self.fails(["synth", p]))
        p = self.write("empty.tsv", "# nothing\n")
        self.assertIn("no phonemes", self.fails(["synth", p]))
        self.assertIn("No such file", self.fails(["synth", self.path("none.lab")]))

    def test_failed_run_leaves_no_output(self):
        out = self.path("out.fap")
        bad = self.write("bad.tsv", "a\t100\nb\t-1\n")
        self.fails(["synth", "-o", out, bad])
        self.assertFalse(os.path.exists(out))
        # A good earlier output survives a bad input given later.
        self.ok(["synth", "-o", out, case("mostra.tsv")])
        with open(out, "rb") as f:
            before = f.read()
        self.fails(["synth", "-o", out, self.path("missing.tsv")])
        with open(out, "rb") as f:
            self.assertEqual(f.read(), before)


CORPUS = os.path.join(SOURCE, "tests", "readers", "corpus")


def corpus(name):
    return os.path.join(CORPUS, name)


class ReaderTests(Base):
    """The library's readers through the program: the phonemes read, the
    options that choose among tiers, speakers and utterances, the time unit,
    the warnings and the hints (the corpus itself: test_readers)."""

    def phonemes(self, *args):
        status, out, err = run(["synth", "--format", "json", *args])
        self.assertEqual(status, 0, err)
        return ([(p["symbol"], round(p["start"], 4), round(p["duration"], 4))
                 for p in json.loads(out)["phonemes"]], err)

    def test_speakers(self):
        ph, err = self.phonemes("--lang", "en", corpus("fave.TextGrid"))
        self.assertEqual([p[0] for p in ph], ["sp", "HH", "AY1", "sp"])
        self.assertIn("warning: %s: 2 speakers ('Jane', 'Bob'): the phones of the first, "
                      "'Jane', are read; name another with --speaker" % corpus("fave.TextGrid"),
                      err)
        ph, err = self.phonemes("--lang", "en", "--speaker", "Bob", corpus("fave.TextGrid"))
        self.assertEqual(ph, [("sp", 0.0, 0.5), ("OW1", 0.5, 0.15), ("sp", 0.65, 0.15)])
        self.assertNotIn("warning", err)
        err = self.fails(["synth", "--speaker", "Zed", corpus("fave.TextGrid")])
        self.assertIn("no speaker named 'Zed' (speakers: 'Jane', 'Bob')", err)
        err = self.fails(["synth", "--tier", "phones", corpus("fave.TextGrid")])
        self.assertIn("no tier named 'phones' (tiers: 'Jane - phone', 'Jane - word', "
                      "'Bob - phone', 'Bob - word')", err)

    def test_tiers_by_what_they_hold(self):
        ph, err = self.phonemes(corpus("emu.TextGrid"))
        self.assertEqual([p[0] for p in ph], ["m", "a", "m", "a"])
        self.assertNotIn("warning", err)
        _, err = self.phonemes(corpus("guess.TextGrid"))
        self.assertIn("the phones are taken from 'tier2', whose labels look most like phones "
                      "(tiers: 'tier1', 'tier2'); name another with --tier", err)
        _, err = self.phonemes(corpus("pauses.TextGrid"))
        self.assertIn("the tier 'phones' is mostly pauses (4 of its 5 intervals)", err)
        self.fails(["synth", "--strict", "-o", self.path("p.fap"), corpus("pauses.TextGrid")])

    def test_utterances(self):
        ph, err = self.phonemes(corpus("two.mlf"))
        self.assertEqual(ph, [("#", 0.0, 0.2), ("a", 0.2, 0.1)])  # the table's pause
        self.assertIn("2 utterances: the first, 'first', is read", err)
        ph, err = self.phonemes("--utterance", "second", corpus("two.mlf"))
        self.assertEqual(ph, [("#", 0.0, 0.1), ("o", 0.1, 0.15)])
        self.assertIn("no utterance named 'third' (utterances: first, second)",
                      self.fails(["synth", "--utterance", "third", corpus("two.mlf")]))

    def test_time_units(self):
        ph, _ = self.phonemes("--lang", "it-festival", corpus("timit.phn"))
        self.assertEqual(ph[-1], ("#", 0.4, 0.1))
        ph, _ = self.phonemes("--time-unit", "8000", corpus("samples.lab"))
        self.assertEqual(ph, [("#", 0.0, 0.1), ("a", 0.1, 0.1), ("#", 0.2, 0.1)])
        self.assertIn("samples.lab:1: 'sil' would last 800 s",
                      self.fails(["synth", corpus("samples.lab")]))
        self.assertIn("time unit 'weeks'", self.fails(["synth", "--time-unit", "weeks",
                                                       corpus("samples.lab")]))
        # HTK's 100 ns read as seconds by the unit named: implausible, said
        p = self.write("ms.lab", "0 10 a\n10 20 b\n20 30 c\n30 40 d\n")
        _, err = self.phonemes("--time-unit", "100ns", p)
        self.assertIn("the phonemes last 0.001 ms on average", err)

    def test_formats_and_hints(self):
        # the first a pause, then the second phoneme
        for name, second in (("gentle.json", ("hh", 0.3, 0.08)), ("maus.par", ("h", 0.2, 0.1)),
                             ("mono.lab", ("m", 0.2, 0.07)), ("states.lab", ("m", 0.2, 0.07)),
                             ("chrono.TextGrid", ("m", 0.2, 0.15)),
                             ("binary.TextGrid", ("\u0283", 0.2, 0.15)),
                             ("ehmm.lab", ("m", 0.24, 0.06)), ("xwaves.segs", ("m", 0.25, 0.07)),
                             ("nul.pho", ("b", 0.1, 0.08))):
            with self.subTest(name=name):
                # the table named, not chosen: its pause is '#'
                ph, _ = self.phonemes("--lang", "it-festival", corpus(name))
                self.assertEqual(ph[0][0], "#")
                self.assertEqual(ph[1], second)
        err = self.fails(["synth", "--in-format", "lab", corpus("maus.par")])
        self.assertIn("hint: %s looks like a BAS Partitur file (MAU: tier), not HTK or MOCHA "
                      "labels (START END PHONE); read it with --in-format partitur"
                      % corpus("maus.par"), err)
        err = self.fails(["synth", "--in-format", "vtt", corpus("maus.par")])
        self.assertIn("segs, lab, timit, mlf, hts, pho, textgrid, partitur, tsv, json or "
                      "gentle", err)
        err = self.fails(["synth", corpus("synthesis.lab")])
        self.assertIn("synthesis.lab:1: a full-context label without times", err)


class WarningTests(Base):
    def test_unknown_phonemes_are_reported(self):
        p = self.write("unknown.tsv", "#\t200\nzz\t80\na1\t120\nzz\t70\n"
                       "qq\t60\n#\t200\n")
        out, err = self.ok(["synth", p])
        read_fap(out)
        warnings = [l for l in err.splitlines() if "warning" in l and "not in table" in l]
        self.assertEqual(len(warnings), 2, err)  # once per symbol
        self.assertRegex(warnings[0], r"^emolip: warning: %s:2: .*zz"
                         % re.escape(p))
        self.assertRegex(warnings[1], r"^emolip: warning: %s:5: .*qq"
                         % re.escape(p))
        _, err = self.ok(["synth", "-q", p])
        self.assertEqual(err, "")

    def test_fallback_marked_in_targets(self):
        p = self.write("unknown.tsv", "#\t200\nzz\t80\na1\t120\n#\t200\n")
        out, _ = self.ok(["synth", "-q", "--format", "targets", p])
        rows = list(csv.DictReader(io.StringIO(out.decode()), delimiter="\t"))
        zz = [r for r in rows if r["symbol"] == "zz"]
        a1 = [r for r in rows if r["symbol"] == "a1"]
        self.assertTrue(zz and all(r["viseme"].endswith("*") for r in zz))
        self.assertTrue(a1 and all(r["viseme"] == "a" for r in a1))


# ---- output formats ----

class OutputFormatTests(Base):
    def test_fap_file_written_straight_or_rewritten(self):
        # synth of one file writes a .fap file's header first, with the frame
        # count it expects, then the frames; a wrong count (forced here) is
        # mended at the end: the file equals what standard output gets
        want, _ = self.ok(["synth", "--name", "x.fap", case("mostra.segs")])
        for off in ("0", "-3", "5", "20000000"):
            p = self.path("x.fap")
            status, _, err = run(["synth", "-o", p, case("mostra.segs")],
                                 env={"EMOLIP_TEST_FRAME_GUESS": off})
            self.assertEqual(status, 0, err)
            with open(p, "rb") as f:
                self.assertEqual(f.read(), want, off)

    def test_fap_is_valid(self):
        for args in ([], ["--fps", "10"], ["--fps", "1000"],
                     ["--emotion", "joy"], ["--emotion", "light-joy"],
                     ["--tension", "strong", "--articulation", "hyper"],
                     ["--rate", "1.5"], ["--no-coarticulation"],
                     ["--fapu", "30,50,51"]):
            with self.subTest(args=args):
                out, _ = self.ok(["synth"] + args + [case("mostra.segs")])
                name, fps, frames = read_fap(out)
                self.assertEqual(name, "emolip")
                want = int(args[1]) if args[:1] == ["--fps"] else 25
                self.assertEqual(fps, want)
                # Frames cover the utterance (1.1324 s) and no more than a
                # frame beyond its end.
                self.assertGreaterEqual(len(frames), int(1.1324 * fps))
                self.assertLessEqual(len(frames), int(1.1324 * fps) + 2)
                self.assertTrue(any(v for f in frames for v in f.values()))

    def test_settings_change_the_output(self):
        base, _ = self.ok(["synth", case("mostra.segs")])
        for args in (["--emotion", "joy"], ["--tension", "strong"],
                     ["--articulation", "hyper"], ["--no-coarticulation"],
                     ["--fapu", "40,60,51"]):
            with self.subTest(args=args):
                out, _ = self.ok(["synth"] + args + [case("mostra.segs")])
                self.assertNotEqual(out, base)

    def test_emotion_file_and_errors(self):
        emo = os.path.join(data_dir(), "data", "emotions", "light-joy.emo")
        if not os.path.exists(emo):
            emo = os.path.join(data_dir(), "emotions", "light-joy.emo")
        a, _ = self.ok(["synth", "--emotion", emo, case("mostra.segs")])
        b, _ = self.ok(["synth", "--emotion", "light-joy", case("mostra.segs")])
        self.assertEqual(a, b)
        err = self.fails(["synth", "--emotion", "bliss", case("mostra.segs")])
        self.assertIn("bliss", err)
        bad = self.write("bad.emo", "emolip-emotion 1\nname bad\n"
                         "neutral 1 1 1 0.5 1 1 1\n")
        err = self.fails(["synth", "--emotion", bad, case("mostra.segs")])
        self.assertIn("LW", err)

    def test_fap_name(self):
        self.ok(["synth", "-o", self.path("my take 1.fap"), case("mostra.tsv")])
        with open(self.path("my take 1.fap")) as f:
            name, _, _ = read_fap(f.read())
        self.assertEqual(name, "my_take_1.fap")
        out, _ = self.ok(["synth", "--name", "joy.fap", case("mostra.tsv")])
        self.assertEqual(read_fap(out)[0], "joy.fap")
        for bad in ("two words", "dir/x.fap", ""):
            with self.subTest(name=bad):
                self.assertIn("--name", self.fails(["synth", "--name", bad,
                                                    case("mostra.tsv")]))

    def test_format_from_extension(self):
        for ext, check in ((".csv", lambda t: t.startswith("time,ULH")),
                           (".json", lambda t: json.loads(t) is not None),
                           (".tsv", lambda t: t.startswith("index\t")),
                           (".fap", lambda t: t.startswith("2.1 "))):
            p = self.path("out" + ext)
            self.ok(["synth", "-o", p, case("mostra.tsv")])
            with open(p) as f:
                self.assertTrue(check(f.read()), ext)

    def test_json_file_and_pipe_alike(self):
        # A file gets the phonemes from the temporary file through the
        # system (copy_file_range); standard output, a pipe, through the
        # program. The bytes are the same, and the phonemes all there.
        p = self.path("whole.json")
        self.ok(["synth", "-o", p, case("mostra.segs")])
        with open(p, "rb") as f:
            written = f.read()
        piped, _ = self.ok(["synth", "--format", "json", case("mostra.segs")])
        self.assertEqual(written, piped)
        doc = json.loads(written)
        self.assertEqual([ph["index"] for ph in doc["phonemes"]],
                         list(range(len(doc["phonemes"]))))
        self.assertGreaterEqual(len(doc["phonemes"]), 8)  # mostra: # m o s t r a #
        self.assertTrue(written.endswith(b"\n]\n}\n"))

    def test_csv(self):
        fap, _ = self.ok(["synth", case("mostra.segs")])
        out, _ = self.ok(["synth", "--format", "csv", case("mostra.segs")])
        text = out.decode()
        rows = list(csv.reader(io.StringIO(text)))
        self.assertEqual(rows[0], ["time"] + LIPS)
        self.assertEqual(len(rows) - 1, len(read_fap(fap)[2]))
        for i, row in enumerate(rows[1:]):
            self.assertEqual(len(row), 8)
            for cell in row:
                self.assertRegex(cell, r"^-?[0-9]+\.[0-9]{4}$")
            self.assertAlmostEqual(float(row[0]), i / 25.0, places=4)
        # Frames start and end at rest.
        self.assertTrue(all(float(c) == 0 for c in rows[1][1:]))
        self.assertTrue(all(float(c) == 0 for c in rows[-1][1:]))

    def test_json(self):
        fap, _ = self.ok(["synth", case("mostra.segs")])
        out, _ = self.ok(["synth", "--format", "json", case("mostra.segs")])
        doc = json.loads(out)
        _, fps, fap_frames = read_fap(fap)
        self.assertEqual(doc["fps"], fps)
        self.assertEqual(len(doc["frames"]), len(fap_frames))
        for frame, values in zip(doc["frames"], fap_frames):
            self.assertEqual({int(k): v for k, v in frame["fap"].items()},
                             values)
            self.assertEqual(sorted(frame["lip"]), sorted(LIPS))
        phonemes = doc["phonemes"]
        self.assertEqual([p["symbol"] for p in phonemes],
                         [s for s, _ in MOSTRA])
        self.assertEqual(phonemes[2]["visemes"], ["o"])
        self.assertTrue(phonemes[2]["stressed"])
        s = phonemes[3]
        self.assertEqual(s["kind"], "consonant")
        self.assertEqual(s["context"], ["o", "a"])
        self.assertTrue(all(0 <= k <= 1 for k in s["k"].values()))
        self.assertEqual(phonemes[0]["kind"], "pause")

    def test_mostra_k_decreases(self):
        """The paper's example: /o/ dominates s t r, less and less."""
        out, _ = self.ok(["synth", "--format", "json", case("mostra.segs")])
        ks = {p["symbol"]: p["k"]["UP"] for p in json.loads(out)["phonemes"]
              if p["symbol"] in ("s", "t", "r")}
        self.assertGreater(ks["s"], ks["t"])
        self.assertGreater(ks["t"], ks["r"])

    def test_targets(self):
        out, _ = self.ok(["synth", "--format", "targets", case("mostra.segs")])
        text = out.decode()
        header = text.splitlines()[0].split("\t")
        for col in ("index", "symbol", "viseme", "param", "time", "value", "k"):
            self.assertIn(col, header)
        rows = list(csv.DictReader(io.StringIO(text), delimiter="\t"))
        self.assertTrue(rows)
        for r in rows:
            self.assertIn(r["param"], LIPS)
            float(r["time"])
            float(r["value"])
        vowels = [r for r in rows if r["symbol"] == "o1"]
        self.assertEqual(len(vowels), 7 * 3)
        self.assertTrue(all(r["k"] == "" for r in vowels))
        cons = [r for r in rows if r["symbol"] == "s"]
        self.assertEqual(len(cons), 7)
        self.assertTrue(all(0 <= float(r["k"]) <= 1 for r in cons))

    def test_english(self):
        out, _ = self.ok(["synth", "--lang", "en", case("good-morning.segs")])
        self.assertGreater(len(read_fap(out)[2]), 25)

    def test_several_inputs_make_one_timeline(self):
        one, _ = self.ok(["synth", "--format", "csv", case("mostra.tsv")])
        two, _ = self.ok(["synth", "--format", "csv", case("mostra.tsv"),
                          case("mostra.lab")])
        n1 = len(one.decode().splitlines()) - 1
        n2 = len(two.decode().splitlines()) - 1
        self.assertGreaterEqual(n2, 2 * n1 - 2)
        out, _ = self.ok(["synth", case("mostra.tsv"), case("mostra.lab")])
        read_fap(out)


# ---- plot ----

class PlotTests(Base):
    def parse(self, path):
        root = ET.parse(path).getroot()
        self.assertEqual(root.tag, SVG + "svg")
        return root

    def test_plot(self):
        p = self.path("mostra.svg")
        self.ok(["plot", case("mostra.segs"), "-o", p])
        root = self.parse(p)
        paths = root.iter(SVG + "path")
        params = [e.get("data-param") for e in paths
                  if e.get("class") == "curve"]
        self.assertEqual(sorted(params), sorted(LIPS + ["LO"]))
        segments = [e for e in root.iter(SVG + "line")
                    if e.get("class") == "segment"]
        self.assertEqual(len(segments), len(MOSTRA) + 1)
        labels = [e.text for e in root.iter(SVG + "text")
                  if e.get("class") == "phoneme"]
        self.assertEqual(labels, [s for s, _ in MOSTRA])
        self.assertTrue(any(e.get("class") == "legend"
                            for e in root.iter(SVG + "g")))
        texts = [e.text for e in root.iter(SVG + "text")]
        self.assertIn("time (s)", texts)
        self.assertTrue(any(t and t.endswith(", mm") for t in texts))

    def test_compare(self):
        for args in (["--compare", "joy"],
                     ["--compare-with", "tension=strong,articulation=hyper"],
                     ["--compare-with", "fapu=30,50,51 emotion=disgust"]):
            with self.subTest(args=args):
                out, _ = self.ok(["plot"] + args + [case("mostra.segs")])
                root = ET.fromstring(out)
                curves = [e for e in root.iter(SVG + "path")
                          if e.get("class") == "curve"]
                self.assertEqual(len(curves), 16)
                dashed = [e for e in curves if e.get("stroke-dasharray")]
                self.assertEqual(len(dashed), 8)
                self.assertEqual({e.get("data-run") for e in dashed}, {"2"})
        self.assertIn("--compare-with", self.fails(
            ["plot", "--compare-with", "speed=3", case("mostra.segs")]))

    def test_labels_are_escaped(self):
        p = self.write("odd.tsv", "<sil>\t100\na&b\t100\n\"\t100\n")
        out, _ = self.ok(["plot", "-q", "--title", "a <b> & c", p])
        root = ET.fromstring(out)
        labels = [e.text for e in root.iter(SVG + "text")
                  if e.get("class") == "phoneme"]
        self.assertEqual(labels[1:], ["a&b", "\""])


# ---- emotion tracks ----

# "mostra" neutral up to the end of /s/, joy from /t/ on (a phoneme takes what
# the track asks for at its middle).
MOSTRA_JOY_FROM = 4


def mostra_track_tsv():
    rows = ["phone\tduration\temotion"]
    for i, (sym, ms) in enumerate(MOSTRA):
        rows.append("%s\t%s\t%s" % (sym, ms, "joy" if i >= MOSTRA_JOY_FROM else "-"))
    return "\n".join(rows) + "\n"


def mostra_track_json():
    return json.dumps({"phonemes": [
        dict({"symbol": sym, "duration": ms / 1000.0},
             **({"emotion": "joy"} if i >= MOSTRA_JOY_FROM else {}))
        for i, (sym, ms) in enumerate(MOSTRA)]})


def mostra_track_textgrid():
    """The short text form: the phones, and an emotion tier."""
    t, phones = 0.0, []
    for sym, ms in MOSTRA:
        phones.append((t, t + ms / 1000.0, sym))
        t += ms / 1000.0
    switch = phones[MOSTRA_JOY_FROM][0]
    emotion = [(0.0, switch, ""), (switch, t, "joy")]
    out = ['File type = "ooTextFile"', 'Object class = "TextGrid"', "", "0",
           "%.4f" % t, "<exists>", "2"]
    for name, ivs in (("phones", phones), ("emotion", emotion)):
        out += ['"IntervalTier"', '"%s"' % name, "0", "%.4f" % t, str(len(ivs))]
        for a, b, text in ivs:
            out += ["%.4f" % a, "%.4f" % b, '"%s"' % text]
    return "\n".join(out) + "\n"


class EmotionTrackTests(Base):
    def synth(self, *args):
        out, _ = self.ok(["synth"] + list(args))
        return out

    def track_file(self, text="0 0.54 neutral\n0.54 9 joy\n", name="track.tsv"):
        return self.write(name, text)

    def test_every_format_gives_the_same_frames(self):
        plain = self.synth(case("mostra.segs"))
        reference = self.synth("--emotion-track", self.track_file(), case("mostra.segs"))
        self.assertNotEqual(reference, plain)
        for name, text in (("t.tsv", mostra_track_tsv()), ("t.json", mostra_track_json()),
                           ("t.TextGrid", mostra_track_textgrid())):
            with self.subTest(format=name):
                self.assertEqual(self.synth(self.write(name, text)), reference)
        # the frames before the switch (and its lookahead) are the plain ones
        _, _, a = read_fap(plain)
        _, _, b = read_fap(reference)
        self.assertEqual(a[:8], b[:8])
        self.assertNotEqual(a[16:22], b[16:22])

    def test_json_says_what_each_phoneme_was_given(self):
        out = self.synth("--format", "json", "--emotion-track", self.track_file(),
                         case("mostra.segs"))
        phonemes = json.loads(out)["phonemes"]
        self.assertEqual([p["emotion"] for p in phonemes],
                         ["neutral"] * MOSTRA_JOY_FROM +
                         ["joy"] * (len(MOSTRA) - MOSTRA_JOY_FROM))
        for p in phonemes:
            self.assertEqual((p["intensity"], p["tension"], p["articulation"]), (1, 0, 0))
        blended = [p for p in phonemes if "blend" in p]
        self.assertTrue(blended)  # the default transition: a blend after the switch
        for p in blended:
            self.assertTrue(0 < p["blend"]["weight"] < 1)
            self.assertEqual(p["blend"]["change"], 1)
            self.assertEqual(sorted(p["blend"]["emotion"]), ["joy", "neutral"])
        out = self.synth("--format", "json", "--transition", "0", "--emotion-track",
                         self.track_file(), case("mostra.segs"))
        self.assertFalse(any("blend" in p for p in json.loads(out)["phonemes"]))
        self.assertIn("--transition", self.fails(["synth", "--transition", "11",
                                                  case("mostra.segs")]))

    def test_json_output_reads_back(self):
        for args in ([], ["--emotion-track", self.track_file(), "--tension", "strong"]):
            with self.subTest(args=args):
                fap = self.synth(*(args + [case("mostra.segs")]))
                js = self.write("out.json", self.synth(*(args + ["--format", "json",
                                                                case("mostra.segs")])).decode())
                # the JSON holds the track: no option needed to play it again
                self.assertEqual(self.synth(js), fap)
                self.assertEqual(self.synth("--in-format", "json", "-q", js), fap)

    def test_intensity_and_qualifiers(self):
        full = self.synth("--emotion-track", self.track_file("0 9 joy\n"), case("mostra.segs"))
        half = self.synth("--emotion-track", self.track_file("0 9 joy 0.5\n"),
                          case("mostra.segs"))
        pct = self.synth("--emotion-track", self.track_file("0 9 joy 50%\n"),
                         case("mostra.segs"))
        self.assertNotEqual(full, half)
        self.assertEqual(half, pct)
        tense = self.synth("--emotion-track", self.track_file(
            "start end emotion tension articulation\n0 0.5 - strong hyper\n"),
            case("mostra.segs"))
        self.assertNotEqual(tense, self.synth(case("mostra.segs")))
        out = self.synth("--format", "json", "--emotion-track", self.track_file(
            "start end emotion tension articulation\n0 0.5 - strong hyper\n"),
            case("mostra.segs"))
        given = [(p["emotion"], p["tension"], p["articulation"])
                 for p in json.loads(out)["phonemes"]]
        self.assertEqual(given[:2], [("neutral", 1, 1)] * 2)
        self.assertEqual(given[-1], ("neutral", 0, 0))
        # a file of the data directory, and a .emo file
        self.synth("--emotion-track", self.track_file("0 9 light-joy\n"), case("mostra.segs"))
        emo = os.path.join(data_dir(), "data", "emotions", "sadness.emo")
        self.synth("--emotion-track", self.track_file("0 9 %s\n" % emo), case("mostra.segs"))

    def test_bad_tracks(self):
        for text, want in (("0 1 joy\n0.5 2 sadness\n", "track.tsv:2:"),
                           ("0 1 joy 2\n", "track.tsv:1:"),
                           ("start end mood\n0 1 joy\n", "unknown column"),
                           ("0 1 joyful\n", "no emotion named 'joyful'"),
                           ("1 0 joy\n", "track.tsv:1:"),
                           ("0 1\n", "expected START END EMOTION")):
            with self.subTest(text=text):
                err = self.fails(["synth", "--emotion-track", self.track_file(text),
                                  case("mostra.segs")])
                self.assertIn(want, err)
        self.assertIn("No such file", self.fails(["synth", "--emotion-track",
                                                  self.path("none.tsv"), case("mostra.segs")]))
        # a bad name in a phoneme file is reported where it is, when used
        bad = self.write("bad.tsv", "phone\tduration\temotion\n#\t300\t-\na\t100\tjoyous\n")
        self.assertIn("bad.tsv:3: no emotion named 'joyous'",
                      self.fails(["synth", bad]))
        for text, want in (("a\t100\tjoy\t7\n", "intensity"),
                           ("phone\tduration\ttension\na\t100\tmighty\n", "tension"),
                           ("phone\tduration\tcolour\na\t100\tred\n", "unknown column")):
            with self.subTest(text=text):
                self.assertIn(want, self.fails(["synth", self.write("x.tsv", text)]))
        err = self.fails(["synth", self.write("x.json", '{"phonemes": [{"symbol": "a", '
                                              '"duration": 0.1, "tension": "mighty"}]}')])
        self.assertIn("x.json:1: phonemes[0].tension", err)

    def test_plot_and_render_show_the_track(self):
        svg, _ = self.ok(["plot", "--emotion-track", self.track_file(), case("mostra.segs")])
        root = ET.fromstring(svg)
        bands = [e for e in root.iter(SVG + "rect") if e.get("class") == "emotion-band"]
        self.assertEqual([b.get("data-emotion") for b in bands], ["neutral", "joy"])
        self.assertAlmostEqual(float(bands[1].get("data-start")), 0.54, places=3)
        plain, _ = self.ok(["plot", case("mostra.segs")])
        self.assertNotIn(b"emotion-band", plain)
        sheet, _ = self.ok(["render", "--emotion-track", self.track_file(),
                            case("mostra.segs")])
        root = ET.fromstring(sheet)
        self.assertEqual([b.get("data-emotion") for b in root.iter(SVG + "rect")
                          if b.get("class") == "emotion-band"], ["neutral", "joy"])
        cells = [b.get("data-emotion") for b in root.iter(SVG + "rect")
                 if b.get("class") == "cell-emotion"]
        self.assertEqual(cells[0], "neutral")
        self.assertEqual(cells[-1], "joy")
        page = self.path("p.html")
        self.ok(["render", "--emotion-track", self.track_file(), "--html", page,
                 case("mostra.segs")])
        with open(page, encoding="utf-8") as f:
            html = f.read()
        self.assertIn('class="now-emotion"', html)
        data = json.loads(html.split('id="emolip-data">', 1)[1].split("</script>", 1)[0])
        self.assertEqual([b[2] for b in data["views"][0]["bands"]], ["neutral", "joy"])
        # the JSON output carries the track to render
        js = self.write("out.json", self.synth("--format", "json", "--emotion-track",
                                               self.track_file(), case("mostra.segs")).decode())
        sheet, _ = self.ok(["render", js])
        self.assertIn(b'data-emotion="joy"', sheet)


# ---- info and check ----

class DataToolTests(Base):
    def test_info(self):
        out, _ = self.ok(["info"])
        text = out.decode()
        for word in ("name", "format", "provenance", "emotions", "visemes",
                     "contexts"):
            self.assertRegex(text, r"(?m)^%s\b" % word)
        self.assertRegex(text, r"(?m)^  a\s+vowel")
        self.assertRegex(text, r"(?m)^  b\s+consonant")
        self.assertIn("neutral", text)

    def test_info_lang(self):
        out, _ = self.ok(["info", "--lang", "it"])
        text = out.decode()
        self.assertRegex(text, r"(?m)^table\s")
        self.assertRegex(text, r"(?m)^  o1\s+vowel\s+o, stressed")
        self.assertRegex(text, r"(?m)^  #\s+pause")
        self.assertIn("no language table", self.fails(["info", "--lang", "xx"])
                      .replace("no language table named", "no language table"))

    def test_check(self):
        root = data_dir()
        good = [p for p in (os.path.join(root, "data", "default.emodb"),
                            os.path.join(root, "lang_tables", "it.tsv"),
                            os.path.join(root, "data", "emotions", "joy.emo"))
                if os.path.exists(p)]
        self.assertTrue(good)
        out, _ = self.ok(["check"] + good)
        self.assertEqual(out.decode().splitlines(),
                         ["%s: ok" % p for p in good])
        bad_emo = self.write("bad.emo", "emolip-emotion 1\nname x\n"
                             "neutral 1 1 1 0.9 1 1 1\n")
        bad_db = self.write("bad.emodb", "emolip-db 99\n")
        other = self.write("other.txt", "# a comment\n\nhello world\n")
        status, out, err = run(["check", good[0], bad_emo, bad_db, other])
        self.assertEqual(status, 2, err)
        self.assertEqual(out.decode().splitlines(), ["%s: ok" % good[0]])
        self.assertIn("%s:" % bad_emo, err)
        self.assertIn("LW", err)
        self.assertIn("%s:1:" % bad_db, err)
        self.assertIn("%s:3: not an emolip data file" % other, err)


# ---- Festival ----

# ---- help, names, warnings, many files, the search path, the shell ----

class HelpTests(Base):
    COMMANDS = ["say", "synth", "plot", "render", "info", "check", "build-db", "evaluate"]

    def help_options(self, command):
        out, _ = self.ok([command, "--help"])
        text = out.decode()
        return text, re.findall(r"^(?:  -\w, |      )(--[\w-]+)", text, re.M)

    def test_each_help_shows_its_own_options(self):
        for command in self.COMMANDS:
            text, opts = self.help_options(command)
            with self.subTest(command=command):
                self.assertTrue(opts)
                self.assertEqual(len(opts), len(set(opts)), opts)
                for opt in opts:  # every option shown is one the command takes
                    _, _, err = run([command, opt + "=x" if opt not in (
                        "--help", "--quiet", "--verbose", "--strict", "--sheet",
                        "--profile", "--points", "--no-coarticulation",
                        "--no-correlation") else opt, "--help"])
                    self.assertNotIn("not an option of this command", err)
                    self.assertNotIn("unknown option", err)
        # notes meant for other commands stay with them
        say, _ = self.help_options("say")
        self.assertNotIn("plot: 100", say)
        self.assertNotIn("evaluate", say)
        render, _ = self.help_options("render")
        self.assertRegex(render, r"--wav FILE\s+read this WAV file")
        self.assertNotIn("also write the audio", render)
        builddb, _ = self.help_options("build-db")
        self.assertNotIn(".fap", builddb)
        self.assertNotIn("'VCV", builddb)
        # the frame rate is the user's choice, and what it costs
        synth, _ = self.help_options("synth")
        self.assertIn("avatars run at 30 or", synth)
        self.assertIn("docs/MODEL.md", synth)

    def test_lang_lists_every_shipped_table(self):
        tables = sorted(f[:-4] for f in os.listdir(os.path.join(SOURCE, "lang_tables"))
                        if f.endswith(".tsv"))
        text, _ = self.help_options("synth")
        found = re.search(r"found: ([\w .-]+)", " ".join(text.split()))
        self.assertTrue(found, text)
        for t in tables:
            self.assertIn(t, found.group(1).split())


class NamesTests(Base):
    def test_names_in_any_case(self):
        ref = self.synth_fap(["--emotion", "joy", "--lang", "it"])
        self.assertEqual(self.synth_fap(["--emotion", "Joy", "--lang", "IT"]), ref)
        self.assertEqual(self.synth_fap(["--emotion", "JOY"]), ref)
        light = self.synth_fap(["--emotion", "light-joy"])
        self.assertEqual(self.synth_fap(["--emotion", "Light-Joy"]), light)
        out, _ = self.ok(["synth", "--rig", "ARKit", "--format", "weights-csv",
                          case("mostra.segs")])
        self.assertTrue(out.startswith(b"time,"))

    def synth_fap(self, extra):
        out, _ = self.ok(["synth", "--name", "x"] + extra + [case("mostra.segs")])
        return out

    def test_levels_people_guess(self):
        normal = self.synth_fap(["--tension", "normal", "--articulation", "medium"])
        for t, a in (("medium", "normal"), ("neutral", "neutral"), ("Normal", "MEDIUM"),
                     ("0", "0")):
            self.assertEqual(self.synth_fap(["--tension", t, "--articulation", a]), normal)
        self.assertEqual(self.synth_fap(["--tension", "Strong"]),
                         self.synth_fap(["--tension", "1"]))
        err = self.fails(["synth", "--tension", "loud", case("mostra.segs")])
        self.assertIn("light, normal or strong (also medium neutral", err)
        err = self.fails(["synth", "--articulation", "2", case("mostra.segs")])
        self.assertIn("hypo, medium or hyper", err)
        err = self.fails(["synth", "--rate", "0.01", case("mostra.segs")])
        self.assertIn("auto or a number from 0.10 to 10", err)


class WarningOnceTests(Base):
    def test_strict_makes_warnings_errors(self):
        p = self.write("w.tsv", "#\t200\nzz\t80\na1\t120\nm\t50\na\t80\n#\t200\n")
        out = self.path("w.fap")
        self.ok(["synth", "-o", out, p])
        err = self.fails(["synth", "--strict", "-o", out, p])
        self.assertIn("1 warning, and --strict makes them errors", err)
        self.fails(["synth", "--strict", "-q", "-o", out, p])  # quiet, still counted
        self.ok(["synth", "--strict", "-o", out, case("mostra.segs")])

    def test_warnings_once_and_in_input_order(self):
        p = self.write("w.tsv", "pau\t100\nzz\t80\nng\t80\nqq\t80\nng\t70\nzz\t50\n"
                       "aa\t90\nuh\t80\nzz\t50\npau\t100\n")
        for args in (["plot", "--compare", "joy", "-o", self.path("p.svg")],
                     ["render", "--compare", "joy", "-o", self.path("r.svg")],
                     ["synth", "-v", "-o", self.path("s.fap")]):
            with self.subTest(command=args[0]):
                _, err = self.ok(args[:1] + ["--lang", "en"] + args[1:] + [p])
                lines = [l for l in err.splitlines() if re.search(r"w\.tsv:\d+: phoneme", l)]
                self.assertEqual(len(lines), len(set(lines)), err)
                where = [int(re.search(r"w\.tsv:(\d+):", l).group(1)) for l in lines]
                self.assertEqual(where, sorted(where), err)
                self.assertEqual([l for l in lines if "'zz'" in l][:1], [l for l in lines
                                                                        if "'zz'" in l])
        _, err = self.ok(["synth", "-v", "--lang", "en", "-o", self.path("s.fap"), p])
        self.assertTrue(any("nearest" in l and "'ng'" in l for l in err.splitlines()), err)

    def test_word_tier_and_empty_input(self):
        _, err = self.ok(["synth", "--tier", "words", "-o", self.path("w.fap"),
                          case("mostra.TextGrid")])
        self.assertIn("are not in the language table 'it'", err)
        self.assertIn("--tier", err)
        self.fails(["synth", "--strict", "--tier", "words", "-o", self.path("w.fap"),
                    case("mostra.TextGrid")])
        empty = self.write("e.lab", "")
        self.assertIn("empty: no phonemes", self.fails(["synth", empty]))


class ManyFilesTests(Base):
    def inputs(self):
        names = []
        for f in ("mostra.lab", "mostra.segs", "good-morning.segs", "mostra.TextGrid"):
            names.append(self.path(f))
            shutil.copy(case(f), names[-1])
        os.rename(self.path("mostra.lab"), self.path("a.lab"))
        names[0] = self.path("a.lab")
        os.rename(self.path("mostra.TextGrid"), self.path("tg.TextGrid"))
        names[3] = self.path("tg.TextGrid")
        return names

    def test_one_file_each_any_jobs(self):
        files = self.inputs()
        bad = self.write("bad.lab", "0 1\n")
        one, many = self.path("one") + "/", self.path("many") + "/"
        err = self.fails(["synth", "-o", one] + files[:2] + [bad] + files[2:])
        self.assertIn("5 files into %s: 4 written, 1 failed: %s" % (one, bad), err)
        err2 = self.fails(["synth", "-j", "3", "-o", many] + files[:2] + [bad] + files[2:])
        # the same messages, in the same order, whatever the jobs
        self.assertEqual(err.replace(one, "D"), err2.replace(many, "D"))
        for name in ("a.fap", "mostra.fap", "good-morning.fap"):
            with open(os.path.join(one, name), "rb") as f1, \
                    open(os.path.join(many, name), "rb") as f2:
                self.assertEqual(f1.read(), f2.read())
        self.assertFalse(os.path.exists(os.path.join(one, "bad.fap")))
        # a file alone gives the same frames as in the batch
        solo, _ = self.ok(["synth", "-o", self.path("solo.fap"), files[0]])
        with open(os.path.join(one, "a.fap"), "rb") as f, open(self.path("solo.fap"),
                                                               "rb") as g:
            self.assertEqual(f.read().split(b"\n", 1)[1], g.read().split(b"\n", 1)[1])

    def test_list_format_and_errors(self):
        files = self.inputs()
        lst = self.write("list.txt", "# inputs\n%s\n\n  %s  \n" % (files[0], files[1]))
        d = self.path("csv") + "/"
        _, err = self.ok(["synth", "--format", "csv", "--list", lst, "-o", d])
        self.assertEqual(sorted(os.listdir(d)), ["a.csv", "mostra.csv"])
        self.assertIn("2 files into %s: 2 written, 0 failed" % d, err)
        same = self.path("x") + "/"
        os.mkdir(self.path("sub"))
        shutil.copy(files[0], self.path("sub/a.lab"))
        err = self.fails(["synth", "-o", same, files[0], self.path("sub/a.lab")])
        self.assertIn("would both be written to", err)
        self.assertIn("give -o DIR/", self.fails(["synth", "-j", "2", files[0]]))
        # an existing directory is one too, without the slash
        os.mkdir(self.path("exists"))
        self.ok(["synth", "-q", "-o", self.path("exists"), files[0]])
        self.assertEqual(os.listdir(self.path("exists")), ["a.fap"])


class SearchPathTests(Base):
    def user_table(self, where):
        with open(os.path.join(SOURCE, "lang_tables", "it.tsv"), encoding="utf-8") as f:
            text = re.sub(r"^name it$", "name de", f.read(), flags=re.M)
        os.makedirs(where, exist_ok=True)
        with open(os.path.join(where, "de.tsv"), "w", encoding="utf-8") as f:
            f.write(text)

    def test_emolip_path_and_the_user_directory(self):
        mine = self.path("mine")
        self.user_table(mine)
        env = {"EMOLIP_PATH": mine, "XDG_DATA_HOME": self.path("xdg")}
        ref, _ = self.ok(["synth", "--name", "x", case("mostra.segs")])
        out, _ = self.ok(["synth", "--name", "x", "--lang", "DE", case("mostra.segs")], env=env)
        self.assertEqual(out, ref)
        info, _ = self.ok(["info"], env=env)
        self.assertRegex(info.decode(), r"tables\s+de de-ipa de-sampa en en-buckeye en-ipa en-sampa en-timit fr fr-ipa fr-mfa1 "
                         r"ipa it it-ipa it-mbrola it-sampa mocha")
        self.assertIn(mine, info.decode())
        # the user's data directory: lang_tables/ in XDG_DATA_HOME/emolip
        self.user_table(self.path("xdg/emolip/lang_tables"))
        out, _ = self.ok(["synth", "--name", "x", "--lang", "de", case("mostra.segs")],
                         env={"XDG_DATA_HOME": self.path("xdg"), "EMOLIP_PATH": ""})
        self.assertEqual(out, ref)
        err = self.fails(["synth", "--lang", "xx", case("mostra.segs")], env=env)
        self.assertIn("no language table named 'xx'; known: de de-ipa de-sampa en en-buckeye en-ipa "
                      "en-sampa en-timit fr fr-ipa fr-mfa1 ipa it it-ipa it-mbrola it-sampa mocha", err)
        self.assertIn("(searched %s, " % mine, err)

    def test_check_then_info_for_a_new_table(self):
        mine = self.path("mine")
        self.user_table(mine)
        out, _ = self.ok(["check", os.path.join(mine, "de.tsv")])
        self.assertIn(": ok", out.decode())
        out, _ = self.ok(["info", "--lang", os.path.join(mine, "de.tsv")])
        self.assertIn("symbols", out.decode())


class ShellTests(Base):
    def test_bash_completion(self):
        out, _ = self.ok(["completion", "bash"])
        script = self.write("emolip.bash", out.decode())
        if not shutil.which("bash"):
            self.skipTest("no bash")
        subprocess.run(["bash", "-n", script], check=True)

        def complete(*words):
            line = " ".join(words)
            code = ('source %s; COMP_WORDS=(%s); COMP_CWORD=%d; _emolip; '
                    'printf "%%s\\n" "${COMPREPLY[@]}"'
                    % (script, " ".join("'%s'" % w for w in (BINARY,) + words),
                       len(words)))
            p = subprocess.run(["bash", "-c", code], stdout=subprocess.PIPE,
                               universal_newlines=True, cwd=self.tmp,
                               env=dict(os.environ, EMOLIP_DATA_DIR=data_dir()))
            return p.stdout.split()
        self.assertIn("synth", complete("sy"))
        self.assertIn("--lang", complete("synth", "--la"))
        self.assertNotIn("--html", complete("synth", "--ht"))
        self.assertIn("--html", complete("render", "--ht"))
        self.assertIn("en", complete("synth", "--lang", ""))
        self.assertIn("light-joy", complete("synth", "--emotion", "li"))
        self.assertEqual(sorted(complete("synth", "--tension", "")),
                         sorted(["light", "normal", "strong", "medium", "neutral",
                                 "relaxed", "tense"]))
        self.assertIn("arkit-csv", complete("synth", "--format", "ar"))
        # every option of every command is offered
        for command in HelpTests.COMMANDS:
            out, _ = self.ok([command, "--help"])
            opts = set(re.findall(r"^(?:  -\w, |      )(--[\w-]+)", out.decode(), re.M))
            self.assertTrue(opts <= set(complete(command, "--")), command)

    def test_zsh_completion(self):
        out, _ = self.ok(["completion", "zsh"])
        text = out.decode()
        self.assertTrue(text.startswith("#compdef emolip"))
        self.assertIn("'--lang=[", text)
        if shutil.which("zsh"):
            script = self.write("_emolip", text)
            subprocess.run(["zsh", "-n", script], check=True)

    def test_manual(self):
        out, _ = self.ok(["manual"])
        text = out.decode()
        self.assertIn(".TH EMOLIP 1", text)
        for command in HelpTests.COMMANDS:
            self.assertIn('.SS "emolip %s' % command.replace("-", "\\-"), text)
        for section in ("NAME", "SYNOPSIS", "ENVIRONMENT", "EXIT STATUS", "SEE ALSO"):
            self.assertIn(".SH " + section, text)
        self.assertIn("EMOLIP_PATH", text)
        if shutil.which("groff"):
            page = self.write("emolip.1", text)
            p = subprocess.run(["groff", "-man", "-Tutf8", "-ww", "-z", page],
                               stderr=subprocess.PIPE, universal_newlines=True)
            self.assertEqual(p.stderr, "")
            p = subprocess.run(["groff", "-man", "-Tutf8", page], stdout=subprocess.PIPE,
                               universal_newlines=True)
            self.assertIn("--lang", p.stdout.replace("\u2010", "-"))


FESTIVAL = shutil.which("festival")
NO_FESTIVAL = "festival is not on PATH: skipping the Festival tests"


@unittest.skipUnless(FESTIVAL, NO_FESTIVAL)
class PhoneSetTests(Base):
    """--lang names a language: the table of its phone set is chosen from
    the input's symbols (lang_tables/README.md), -v says which."""

    # "the cat" and more in SAMPA, as MBROLA's English voices read it
    SAMPA_PHO = ("; SAMPA English for an MBROLA voice\n"
                 "_ 200\nD 60\n@ 50\nk 80\n{ 140\nt 90\n_ 100\nV 120\nS 110\nT 90\n"
                 "N 80\n_ 200\n")

    def visemes(self, args):
        """symbol -> viseme of each pushed phoneme (the targets output)."""
        out, err = self.ok(["synth", "--format", "targets"] + args)
        parts = {}  # index -> (symbol, [visemes]); a diphthong has two
        for r in csv.DictReader(io.StringIO(out.decode()), delimiter="\t"):
            if r["param"] == "ULH":
                sym, vis = parts.setdefault(r["index"], (r["symbol"], []))
                v = r["viseme"].rstrip("*")
                if v not in vis:
                    vis.append(v)
        return {sym: "+".join(vis) for sym, vis in parts.values()}, err

    def test_lang_en_chooses_sampa_for_a_sampa_pho(self):
        p = self.write("cat.pho", self.SAMPA_PHO)
        vis, err = self.visemes(["--lang", "en", "-v", p])
        self.assertIn("emolip: note: %s: --lang en: the table en-sampa knows 100%% of its "
                      "phonemes, the most of the tables of 'en' (its phone set: SAMPA and "
                      "X-SAMPA English" % p, err)
        self.assertEqual([l for l in err.splitlines()
                          if "warning" in l and "no exact viseme" not in l], [])
        self.assertEqual(vis["V"], "e")    # the vowel of "but", not the consonant v
        self.assertEqual(vis["S"], "SS")   # sh, rounded: not s
        self.assertEqual(vis["T"], "th")
        self.assertEqual(vis["D"], "th")
        self.assertEqual(vis["{"], "a")
        # chosen or forced, the same frames; the JSON names the table
        chosen, _ = self.ok(["synth", "-q", "--lang", "en", "--format", "csv", p])
        forced, _ = self.ok(["synth", "-q", "--lang", "en-sampa", "--format", "csv", p])
        self.assertEqual(chosen, forced)
        out, _ = self.ok(["synth", "-q", "--lang", "en", "--format", "json", p])
        self.assertEqual(json.loads(out)["language"], "en-sampa")
        # without -v, nothing is said
        _, err = self.ok(["synth", "--lang", "en", p])
        self.assertEqual(err, "")

    def test_forced_table_warns(self):
        p = self.write("cat.pho", self.SAMPA_PHO)
        vis, err = self.visemes(["--lang", "en-arpabet", p])
        self.assertIn("'{' is not in table 'en'", err)
        self.assertEqual(vis["V"], "v")  # what en's folded case makes of it
        err = self.fails(["synth", "--strict", "--lang", "en-arpabet", p])
        self.assertIn("--strict makes them errors", err)

    def test_arpabet_stays_en(self):
        p = self.write("hello.lab", "0.0 0.2 sil\n0.2 0.3 HH\n0.3 0.4 AH0\n0.4 0.5 L\n"
                       "0.5 0.7 OW1\n0.7 0.8 spn\n0.8 1.0 sil\n")
        vis, err = self.visemes(["--lang", "en", "-v", p])
        self.assertIn("the table en knows 100% of its phonemes", err)
        self.assertEqual(vis["OW1"], "o+u")
        self.assertEqual(vis["spn"], "e")  # speech the aligner did not know: not a pause

    def test_timit_and_buckeye(self):
        p = self.write("she.lab", "0.00 0.10 h#\n0.10 0.20 sh\n0.20 0.30 iy\n"
                       "0.30 0.35 bcl\n0.35 0.40 b\n0.40 0.50 ae\n0.50 0.55 epi\n"
                       "0.55 0.60 q\n0.60 0.70 ix\n0.70 0.80 h#\n")
        vis, err = self.visemes(["--lang", "en", "-v", p])
        self.assertIn("the table en-timit knows 100%", err)
        self.assertEqual(vis["bcl"], "b")  # the closure of b: lips closed
        self.assertEqual(vis["epi"], "-")  # a pause
        self.assertEqual(vis["q"], "k")    # a glottal stop, not a vowel
        p = self.write("buck.lab", "0.0 0.2 {B_TRANS}\n0.2 0.4 IVER\n0.4 0.5 dh\n"
                       "0.5 0.6 aan\n0.6 0.7 VOCNOISE\n0.7 0.8 m\n0.8 1.0 {E_TRANS}\n")
        vis, err = self.visemes(["--lang", "en", "-v", p])
        self.assertIn("the table en-buckeye knows 100%", err)
        # every pause and noise label is a pause
        for label in ("{B_TRANS}", "IVER", "VOCNOISE", "{E_TRANS}"):
            self.assertEqual(vis[label], "-", label)
        self.assertEqual(vis["aan"], "a")

    def test_ipa_and_maus(self):
        p = self.write("ipa.lab", "0.0 0.2 sil\n0.2 0.3 tʰ\n0.3 0.5 ˈaː\n0.5 0.6 t͡ʃ\n"
                       "0.6 0.8 sil\n")
        vis, err = self.visemes(["--lang", "en", "-v", p])
        self.assertIn("the table en-ipa knows 100%", err)
        self.assertEqual((vis["tʰ"], vis["ˈaː"], vis["t͡ʃ"]), ("t", "a", "tS"))
        p = self.write("maus.lab", "0.0 0.2 <p:>\n0.2 0.3 g\n0.3 0.5 u:\n0.5 0.6 t\n"
                       "0.6 0.7 @\n0.7 0.8 n\n0.8 1.0 <p:>\n")
        vis, err = self.visemes(["--lang", "de", "-v", p])
        self.assertIn("the table de-sampa knows 100%", err)
        self.assertEqual(vis["<p:>"], "-")
        self.assertEqual(vis["u:"], "u")

    def test_a_tie_that_reads_differently_warns(self):
        # "balle" has nothing but symbols SAMPA and MFA 1.x French share, and
        # @ is the schwa in one and the nasal a in the other
        p = self.write("balle.pho", "_ 100\nb 80\na 120\nl 70\n@ 100\n_ 100\n")
        _, err = self.ok(["synth", "--lang", "fr", "-o", self.path("a.fap"), p])
        self.assertIn("emolip: warning: %s: --lang fr: the tables fr and fr-mfa1 know as "
                      "many of its phonemes (100%%) but read '@' differently (o, a): fr was "
                      "taken, the first in their order; give --lang fr or --lang fr-mfa1 for "
                      "the phone set it is in" % p, err)
        err = self.fails(["synth", "--strict", "--lang", "fr", "-o", self.path("b.fap"), p])
        self.assertIn("--strict makes them errors", err)
        _, err = self.ok(["synth", "--lang", "fr-mfa1", "-o", self.path("c.fap"), p])
        self.assertEqual(err, "")
        # a word with a symbol only one of them has: no doubt
        p = self.write("bonjour.pho", "_ 100\nb 80\no~ 120\nZ 70\nu 100\nR 70\n_ 100\n")
        _, err = self.ok(["synth", "--lang", "fr", "-o", self.path("d.fap"), p])
        self.assertEqual(err, "")

    def test_mostly_unknown_everywhere(self):
        p = self.write("words.lab", "0.0 0.3 hello\n0.3 0.6 world\n0.6 0.9 again\n")
        _, err = self.ok(["synth", "--lang", "en", p])
        self.assertIn("3 of its 3 phonemes are not in the language table", err)
        self.assertIn("the one of 'en' that knows most of them", err)
        err = self.fails(["synth", "--strict", "--lang", "en", p])
        self.assertIn("--strict makes them errors", err)

    def test_every_table_checks(self):
        tables = sorted(os.path.join(SOURCE, "lang_tables", f)
                        for f in os.listdir(os.path.join(SOURCE, "lang_tables"))
                        if f.endswith(".tsv"))
        self.assertGreaterEqual(len(tables), 16)
        out, err = self.ok(["check"] + tables)
        self.assertEqual(out.decode().splitlines(), ["%s: ok" % t for t in tables])
        self.assertEqual(err, "")


class FestivalTests(Base):
    def test_say_italian(self):
        out, _ = self.ok(["say", "--lang", "it", "--emotion", "joy",
                          "buongiorno a tutti"])
        name, fps, frames = read_fap(out)
        self.assertEqual((name, fps), ("emolip", 25))
        self.assertGreater(len(frames), 25)

    def test_say_english(self):
        p = self.path("hello.fap")
        self.ok(["say", "--lang", "en", "-o", p, "good morning"])
        with open(p) as f:
            name, _, frames = read_fap(f.read())
        self.assertEqual(name, "hello.fap")
        self.assertGreater(len(frames), 25)

    def test_mostra_say_equals_synth(self):
        said, _ = self.ok(["say", "--lang", "it", "mostra"])
        synthesized, _ = self.ok(["synth", "--lang", "it",
                                  case("mostra.segs")])
        self.assertEqual(said, synthesized)
        for fmt in ("csv", "json"):
            a, _ = self.ok(["say", "--lang", "it", "--format", fmt, "mostra"])
            b, _ = self.ok(["synth", "--format", fmt, case("mostra.segs")])
            self.assertEqual(a, b)

    def test_lines_of_standard_input(self):
        text = "mostra\n\nmamma\n\"chiudo\" \\ la porta\ncitt\u00e0\n"
        out, err = self.ok(["say", "--lang", "it", "--format", "json"],
                           stdin=text.encode("utf-8"))
        doc = json.loads(out)
        symbols = [p["symbol"] for p in doc["phonemes"]]
        self.assertEqual(symbols[:8], ["#", "m", "o1", "s", "t", "r", "a", "#"])
        self.assertEqual(symbols[8:15], ["#", "m", "a1", "m", "m", "a", "#"])
        self.assertEqual([f["index"] for f in doc["frames"]],
                         list(range(len(doc["frames"]))))
        self.assertNotIn("could not say", err)
        self.assertNotIn("left out", err)  # "citt\u00e0" is Latin-1
        fap, _ = self.ok(["say", "--lang", "it"], stdin=text.encode("utf-8"))
        self.assertEqual(len(read_fap(fap)[2]), len(doc["frames"]))

    def test_nothing_to_say(self):
        out, err = self.ok(["say", "--lang", "en"], stdin=b"...\nhello\n")
        self.assertIn("<stdin>:1: nothing to say", err)
        read_fap(out)

    def test_wav(self):
        wav = self.path("out.wav")
        out, _ = self.ok(["say", "--lang", "en", "--wav", wav], stdin=b"good "
                         b"morning\nhello world\n")
        _, fps, frames = read_fap(out)
        with wave.open(wav) as w:
            seconds = w.getnframes() / w.getframerate()
        self.assertAlmostEqual(seconds, len(frames) / fps, delta=2.0 / fps)

    def test_the_same_frames_with_and_without_audio(self):
        # without --wav, Festival skips its waveform: the segments it gives
        # must be the ones it gives with the audio, for both voices
        for lang, text in (("en", b"Open the crate, but don't break 42 glasses.\nhello"),
                           ("it", b"la mostra apre domani mattina alle dieci\nciao")):
            wav = self.path(lang + ".wav")
            with_audio, _ = self.ok(["say", "--lang", lang, "--wav", wav], stdin=text)
            without, err = self.ok(["say", "-v", "--lang", lang], stdin=text)
            self.assertEqual(with_audio, without)
            # -v says where each line's time went
            self.assertRegex(err, r"<stdin>:2: Festival [0-9.]+ ms, the animation [0-9.]+ ms")

    def test_unknown_voice(self):
        err = self.fails(["say", "--voice", "no_such_voice", "hello"])
        self.assertIn("no voice 'no_such_voice'", err)
        self.assertIn("--voice", self.fails(["say", "--voice", "a(b)", "x"]))


@unittest.skipUnless(FESTIVAL, NO_FESTIVAL)
class FestivalMarkupTests(Base):
    def say(self, lang, text, *args, stdin=None):
        cmd = ["say", "--lang", lang, "--format", "json"] + list(args)
        out, _ = self.ok(cmd + ([] if stdin is not None else [text]), stdin=stdin)
        return json.loads(out)

    def words(self, doc):
        return [(p["symbol"], p["emotion"], p["tension"]) for p in doc["phonemes"]]

    def test_markup_marks_words(self):
        doc = self.say("en", 'I am sorry. <emotion name="joy">But look, it worked!</emotion>')
        given = self.words(doc)
        sorry = [g for g in given if g[0] == "iy"]  # "sorry"
        worked = [g for g in given if g[0] == "er"]  # "worked"
        self.assertEqual(sorry[0][1], "neutral")
        self.assertEqual(worked[0][1], "joy")
        self.assertEqual(given[0][1], "neutral")
        doc = self.say("it", 'Mi dispiace, <emotion name="sadness" intensity="60%">'
                       '<tension level="strong">davvero</tension></emotion>. Ma guarda!')
        given = [(p["symbol"], p["emotion"], p["intensity"], p["tension"])
                 for p in doc["phonemes"]]
        self.assertIn(("e1", "sadness", 0.6, 1), given)   # davvero
        self.assertEqual(given[-2][1:], ("neutral", 1, 0))  # guarda

    def test_markup_changes_nothing_else(self):
        plain, _ = self.ok(["say", "--lang", "en", "good morning, how are you?"])
        wrapped, _ = self.ok(["say", "--lang", "en",
                              "<speak>good morning, <!-- hi --> how are you?</speak>"])
        self.assertEqual(plain, wrapped)
        for text in ("3 < 4 and Tom &amp; Jerry", "a <3 b"):
            with self.subTest(text=text):
                doc = self.say("en", text)
                self.assertTrue(all(p["emotion"] == "neutral" for p in doc["phonemes"]))

    def test_markup_across_lines(self):
        text = 'ciao <emotion name="joy">come\nstai</emotion> oggi\nbene\n'
        doc = self.say("it", None, stdin=text.encode())
        emotions = [p["emotion"] for p in doc["phonemes"]]
        self.assertIn("joy", emotions)
        self.assertEqual(emotions[-1], "neutral")

    def test_malformed_markup(self):
        for text, where in (('<emotion>x</emotion>', "<text>:1:1:"),
                            ('ciao <emotion name="joy">x', "<text>:1:6:"),
                            ('x </tension>', "<text>:1:3:"),
                            ('<emotion name="joy">a</tension>', "<text>:1:22:"),
                            ('<foo>x</foo>', "unknown element 'foo'"),
                            ('<tension level=strong>x</tension>', "not quoted"),
                            ('<emotion name="happy">x</emotion>', "no emotion named 'happy'"),
                            ('<emotion name="joy" intensity="2">x</emotion>', "intensity")):
            with self.subTest(text=text):
                self.assertIn(where, self.fails(["say", "--lang", "it", text]))
        err = self.fails(["say", "--lang", "it"], stdin=b'uno\ndue <emotion name="joy">tre\n')
        self.assertIn("<stdin>:2:5: markup: <emotion> is never closed", err)


@unittest.skipUnless(FESTIVAL, NO_FESTIVAL)
class FestivalBatchTests(Base):
    def test_nothing_to_say_is_an_error(self):
        for text in ("", "   ", "..."):
            out = self.path("e.fap")
            err = self.fails(["say", "-o", out, text])
            self.assertIn("nothing to say", err)
            self.assertFalse(os.path.exists(out), text)
        self.assertIn("nothing to say", self.fails(["say", "-o", self.path("e.fap")],
                                                   stdin=b"\n  \n"))

    def test_a_file_a_line(self):
        lines = "ciao\n\nbuongiorno a tutti\nzzz <emotion name=\"joy\">mamma</emotion>\n"
        one, many = self.path("one") + "/", self.path("many") + "/"
        _, err1 = self.ok(["say", "--lang", "it", "-o", one], stdin=lines.encode())
        lst = self.write("lines.txt", lines)
        _, err2 = self.ok(["say", "--lang", "it", "-j", "2", "--list", lst, "-o", many,
                           "--wav", self.path("wav") + "/"])
        self.assertEqual(sorted(os.listdir(one)), ["0001.fap", "0003.fap", "0004.fap"])
        self.assertEqual(sorted(os.listdir(self.path("wav"))),
                         ["0001.wav", "0003.wav", "0004.wav"])
        self.assertIn("3 lines into %s: 3 written, 0 failed" % one, err1)
        for name in os.listdir(one):
            with open(one + name, "rb") as a, open(many + name, "rb") as b:
                self.assertEqual(a.read(), b.read())
        # line 3 alone is the same utterance
        self.ok(["say", "--lang", "it", "-o", self.path("alone.fap"), "buongiorno a tutti"])
        with open(one + "0003.fap", "rb") as a, open(self.path("alone.fap"), "rb") as b:
            self.assertEqual(a.read().split(b"\n", 1)[1], b.read().split(b"\n", 1)[1])


class FestivalMissingTests(Base):
    def test_missing_festival(self):
        empty = self.path("bin")
        os.mkdir(empty)
        err = self.fails(["say", "hello"], env={"PATH": empty,
                                                 "EMOLIP_FESTIVAL": ""})
        self.assertIn("emolip: festival is not installed; install it with: "
                      "apt-get install festival festvox-kallpc16k "
                      "festvox-italp16k", err)


def main():
    global BINARY
    args = sys.argv[1:]
    if args and not args[0].startswith("-") and os.path.exists(args[0]):
        BINARY = os.path.abspath(args.pop(0))
    else:
        BINARY = os.environ.get("EMOLIP_CLI")
    if not BINARY or not os.path.exists(BINARY):
        sys.exit("usage: test_cli.py EMOLIP_BINARY [core|festival] (or set "
                 "EMOLIP_CLI)")
    group = args.pop(0) if args and args[0] in ("core", "festival") else None
    loader = unittest.TestLoader()
    module = sys.modules[__name__]
    if args:
        suite = loader.loadTestsFromNames(args, module)
    else:
        suite = unittest.TestSuite()
        for name in dir(module):
            obj = getattr(module, name)
            if not (isinstance(obj, type) and issubclass(obj, Base)) or \
                    obj is Base:
                continue
            festival = name.startswith("Festival")
            if group == "core" and festival or group == "festival" and \
                    not festival:
                continue
            suite.addTests(loader.loadTestsFromTestCase(obj))
    if group == "festival" and not FESTIVAL:
        print(NO_FESTIVAL)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    sys.exit(0 if result.wasSuccessful() else 1)


if __name__ == "__main__":
    main()
