"""The idiomatic Python layer end to end on the shipped data."""

import math
import os
import tempfile
import threading
import unittest
import warnings

from _setup import GOOD_MORNING, MAMMA, MOSTRA, ROOT, durations

import emolip
from emolip import _ffi


class LibraryTest(unittest.TestCase):
    def test_versions_agree(self):
        self.assertEqual(emolip.library_version(), _ffi.EMOLIP_VERSION_STRING)
        self.assertEqual(emolip.__version__, _ffi.EMOLIP_VERSION_STRING)

    def test_names(self):
        self.assertEqual(emolip.LIPS, ("ULH", "LLH", "JAW", "LW", "UP", "LP", "LC"))
        self.assertEqual(emolip.EMOTIONS[0], "neutral")
        self.assertEqual(emolip.EMOTIONS[-1], "sadness")
        self.assertEqual(emolip.Status.ERR_PARSE, -4)
        self.assertEqual(emolip.Status.DONE, 2)


class DataTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.db = emolip.Database()
        cls.it = emolip.Language("it")

    def test_database(self):
        db = self.db
        self.assertEqual(db.name, "default")
        self.assertTrue(db.provenance)
        a = db.viseme("a")
        self.assertEqual((a.kind, a.points), ("vowel", 3))
        self.assertEqual(db.viseme(a.index), a)
        self.assertIn("joy", db.emotions)
        self.assertTrue(db.has_emotion("joy"))
        self.assertEqual(len(db.default_fapu), 3)
        t, v = db.target("a", "LLH", point=0, slot=1)
        self.assertTrue(0 <= t <= 1)
        self.assertGreater(db.duration("a", slot=1), 0)
        with self.assertRaises(emolip.EmolipError) as cm:
            db.viseme("nope")
        self.assertEqual(cm.exception.status, emolip.Status.ERR_NOT_FOUND)

    def test_explicit_path_and_text(self):
        path = os.path.join(ROOT, "data", "default.emodb")
        db = emolip.Database(path)
        self.assertEqual(db.path, path)
        with open(path, "rb") as f:
            db2 = emolip.Database.from_text(f.read(), "copy.emodb")
        self.assertEqual(len(db2.visemes), len(db.visemes))

    def test_loader_errors_carry_file_and_line(self):
        with self.assertRaises(emolip.EmolipError) as cm:
            emolip.Database.from_text("emolip-db 1\nnonsense here\n", "bad.emodb")
        self.assertLess(cm.exception.status, 0)
        self.assertTrue(str(cm.exception).startswith("bad.emodb:"), str(cm.exception))
        with self.assertRaises(emolip.EmolipError) as cm:
            emolip.Database("/nonexistent/x.emodb")
        self.assertEqual(cm.exception.status, emolip.Status.ERR_IO)
        self.assertIn("/nonexistent/x.emodb", str(cm.exception))

    def test_languages(self):
        self.assertEqual(self.it.name, "it")
        self.assertIn("a1", self.it.symbols)
        self.assertTrue({"it", "en", "fr"} <= set(emolip.Language.available()))
        look = self.it.lookup("a1", self.db)
        self.assertEqual((look.kind, look.source, look.visemes, look.stress),
                         ("vowel", "table", ("a",), True))
        self.assertFalse(look.fallback)
        self.assertEqual(self.it.lookup("#", self.db).kind, "pause")
        self.assertEqual(self.it.pause_symbol(self.db), "#")
        en = emolip.Language("en")
        self.assertEqual(en.pause_symbol(self.db), "pau")
        self.assertEqual(en.lookup("AH0", self.db).stress, False)
        self.assertEqual(emolip.Language(os.path.join(ROOT, "lang_tables", "fr.tsv")).name, "fr")
        with self.assertRaises(emolip.EmolipError) as cm:
            emolip.Language("xx")
        self.assertEqual(cm.exception.status, emolip.Status.ERR_NOT_FOUND)

    def test_emotions(self):
        joy = emolip.Emotion.recorded("joy")
        self.assertEqual(joy.name, "joy")
        self.assertEqual(joy.matrix[1], (1.0,) * 7)
        self.assertEqual(emolip.Emotion.recorded(6).name, "sadness")
        rows = [[0.0] * 7 for _ in range(7)]
        rows[0] = [0.25] * 7
        rows[1] = [0.75] * 7
        mine = emolip.Emotion.from_matrix(rows, name="mostly-joy")
        self.assertEqual(mine.name, "mostly-joy")
        self.assertEqual(mine.weights("LW"), {"neutral": 0.25, "joy": 0.75})
        self.assertEqual(emolip.Emotion.mix({"neutral": 0.25, "joy": 0.75}).matrix, mine.matrix)
        self.assertEqual(emolip.Emotion.named("light-joy").name, "light-joy")
        light = emolip.Emotion.load(os.path.join(ROOT, "data", "emotions", "light-joy.emo"))
        self.assertAlmostEqual(sum(r[3] for r in light.matrix), 1.0)
        with self.assertRaises(emolip.EmolipError) as cm:
            emolip.Emotion.from_matrix([[1.0] * 7] * 7)
        self.assertIn("ULH", str(cm.exception))
        with self.assertRaises(emolip.EmolipError):
            emolip.Emotion.from_matrix([[1.0] * 6] * 7)
        with self.assertRaises(emolip.EmolipError):
            emolip.Emotion.named("no-such-emotion")


class SessionTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.db = emolip.Database()
        cls.it = emolip.Language("it")

    def test_synthesize(self):
        frames = emolip.synthesize(durations(MOSTRA), lang="it", emotion="joy")
        self.assertIsInstance(frames, emolip.FrameList)
        self.assertGreaterEqual(len(frames), 28)
        for i, f in enumerate(frames):
            self.assertIsInstance(f, emolip.Frame)
            self.assertEqual(f.index, i)
            self.assertAlmostEqual(f.time, i / 25)
            self.assertEqual(len(f.lip), 7)
            self.assertEqual(len(f.fap), 68)
            self.assertEqual(len(f.mask), 68)
            self.assertTrue(all(math.isfinite(v) for v in f.lip))
        self.assertGreater(max(frames.lip("opening")), 1.0)
        self.assertEqual(frames[10].lip.opening, frames[10].lip.ULH + frames[10].lip.LLH)
        self.assertEqual(frames.lip("ULH")[10], frames[10].lip[0])
        self.assertTrue(all(f.phoneme is None or 0 <= f.phoneme < len(MOSTRA) for f in frames))
        self.assertEqual(frames[10].phoneme, 2, "o1 sounds at 0.40 s")

    def test_streaming_equals_batch(self):
        phonemes = durations(MOSTRA)
        batch = emolip.synthesize(phonemes, lang=self.it, db=self.db)
        s = emolip.Session(self.db, self.it, block=3)
        got, early = [], 0
        for sym, d in phonemes:
            s.push(sym, d)
            got.extend(s)
        early = len(got)
        s.finish()
        got.extend(s)
        self.assertTrue(s.done)
        self.assertGreater(early, 0, "frames are released before the end")
        self.assertEqual(got, list(batch))
        self.assertEqual(s.counter("frames"), len(batch))
        self.assertEqual(s.counter("total_frames"), len(batch))

    def test_pull_one_by_one(self):
        s = emolip.Session(self.db, self.it)
        self.assertIsNone(s.pull())
        s.push_many(durations(MAMMA))
        s.finish()
        frames = []
        while True:
            f = s.pull()
            if f is None:
                break
            frames.append(f)
        self.assertTrue(s.done)
        self.assertEqual(frames, list(emolip.synthesize(durations(MAMMA))))

    def test_settings(self):
        phonemes = durations(MOSTRA)
        base = emolip.synthesize(phonemes)
        fast = emolip.synthesize(phonemes, fps=50)
        self.assertGreater(len(fast), len(base))
        strong = emolip.synthesize(phonemes, tension="strong", articulation="hyper")
        self.assertNotEqual([f.lip for f in strong], [f.lip for f in base])
        off = emolip.synthesize(phonemes, coarticulation=False)
        self.assertNotEqual([f.lip for f in off], [f.lip for f in base])
        s = emolip.Session(self.db, self.it, fps=30, tension=0.5, rate=1.5,
                           fapu=(31, 52, 50))
        self.assertEqual(s.fps, 30)
        self.assertEqual(s.get("TENSION"), 0.5)
        self.assertEqual(s.get("rate"), 1.5)
        self.assertEqual(s.get("FAPU_MW0"), 52)
        with self.assertRaises(emolip.EmolipError) as cm:
            emolip.Session(self.db, self.it, fps=0)
        self.assertEqual(cm.exception.status, emolip.Status.ERR_RANGE)
        with self.assertRaises(emolip.EmolipError):
            emolip.Session(self.db, self.it, tension="enormous")
        # the lead of the lips: the database's by default, or the caller's
        self.assertEqual(emolip.Session(self.db, self.it).get("lead"), -1)
        self.assertEqual(emolip.Session(self.db, self.it, lead=0.05).get("LEAD"), 0.05)
        with self.assertRaises(emolip.EmolipError) as cm:
            emolip.Session(self.db, self.it, lead=0.5)
        self.assertEqual(cm.exception.status, emolip.Status.ERR_RANGE)
        early = emolip.synthesize(phonemes, lead=0.08, fps=100)
        late = emolip.synthesize(phonemes, lead=0.0, fps=100)
        # the same curve, 80 ms earlier: frame i of one is frame i + 8 of the other
        # in the middle of the utterance
        self.assertEqual(len(early), len(late))
        mid = range(len(late) // 3, 2 * len(late) // 3)
        self.assertAlmostEqual(max(abs(early[i].lip[1] - late[i + 8].lip[1]) for i in mid),
                               0.0, places=9)

    def test_errors(self):
        s = emolip.Session(self.db, self.it)
        with self.assertRaises(emolip.EmolipError) as cm:
            s.push("a", -1)
        self.assertEqual(cm.exception.status, emolip.Status.ERR_RANGE)
        self.assertTrue(cm.exception.message)
        with self.assertRaises(emolip.EmolipError) as cm:
            s.push("a\0b", 0.1)
        self.assertEqual(cm.exception.status, emolip.Status.ERR_ARG)
        s.finish()
        with self.assertRaises(emolip.EmolipError) as cm:
            s.push("a", 0.1)
        self.assertEqual(cm.exception.status, emolip.Status.ERR_STATE)
        s.reset()
        s.push("a", 0.1)
        s.close()
        with self.assertRaises(emolip.EmolipError):
            s.push("a", 0.1)
        with self.assertRaises(emolip.EmolipError) as cm:
            s2 = emolip.Session(self.db, self.it)
            s2.push_many([("#", 0.2), ("a", 0.1), ("m", float("nan"))])
        self.assertEqual(cm.exception.status, emolip.Status.ERR_RANGE)

    def test_unknown_symbol_warns(self):
        s = emolip.Session(self.db, self.it)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            s.push("#", 0.2)
            s.push("qq", 0.1)
        self.assertEqual(len(caught), 1)
        self.assertTrue(issubclass(caught[0].category, emolip.FallbackWarning))
        self.assertIn("qq", str(caught[0].message))
        self.assertEqual(s.counter("unknown"), 1)

    def test_every_fallback_warns_once(self):
        # two unknown symbols, one of them twice: two warnings, in input order
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            emolip.synthesize([("#", 0.2), ("zz", 0.1), ("a1", 0.1), ("qq", 0.1),
                               ("zz", 0.1), ("#", 0.2)])
        texts = [str(w.message) for w in caught if issubclass(w.category, emolip.FallbackWarning)]
        self.assertEqual(len(texts), 2, texts)
        self.assertIn("'zz'", texts[0])
        self.assertIn("phoneme 1 ", texts[0])
        self.assertIn("'qq'", texts[1])
        self.assertIn("phoneme 3 ", texts[1])

    def test_designed_fallbacks_warn_only_when_asked(self):
        # English ng has no viseme of its own: the nearest, by design
        ph = durations(GOOD_MORNING)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            emolip.synthesize(ph, lang="en")
        self.assertEqual([w for w in caught if issubclass(w.category, emolip.FallbackWarning)], [])
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            emolip.synthesize(ph, lang="en", warn_nearest=True)
        texts = [str(w.message) for w in caught if issubclass(w.category, emolip.FallbackWarning)]
        self.assertTrue(texts and all("nearest" in t for t in texts), texts)
        self.assertTrue(any("'ng'" in t for t in texts), texts)

    def test_silence_as_empty_symbol(self):
        a = emolip.synthesize([("", 0.3)] + durations(MOSTRA)[1:-1] + [("", 0.4)])
        b = emolip.synthesize(durations(MOSTRA))
        self.assertEqual(list(a), list(b))

    def test_infos(self):
        s = emolip.Session(self.db, self.it, info=True)
        s.push_many(durations(MOSTRA))
        s.finish()
        list(s)
        infos = s.infos()
        self.assertEqual([i.symbol for i in infos], [p for p, _ in MOSTRA])
        s_ = infos[3]
        self.assertEqual((s_.kind, s_.visemes, s_.fallback), ("consonant", ("s",), False))
        self.assertEqual(set(s_.k), set(emolip.LIPS))
        self.assertTrue(all(0 <= v <= 1 for v in s_.k.values() if v is not None))
        self.assertEqual(s_.context, ("o", "a"))
        o = infos[2]
        self.assertEqual((o.kind, o.stressed, o.k), ("vowel", True, None))
        for lip in emolip.LIPS:
            self.assertTrue(o.targets[lip])
            for t, _v in o.targets[lip]:
                self.assertTrue(o.start - 0.1 <= t <= o.start + o.duration + 0.1)
        self.assertEqual(infos[0].kind, "pause")
        with self.assertRaises(emolip.EmolipError):
            emolip.Session(self.db, self.it).infos()

    def test_session_keeps_its_data_alive(self):
        s = emolip.Session(emolip.Database(), emolip.Language("en"))
        import gc
        gc.collect()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", emolip.FallbackWarning)  # ng has no viseme
            s.push_many(durations(GOOD_MORNING))
        s.finish()
        self.assertGreater(len(list(s)), 20)

    def test_threads_share_a_database(self):
        phonemes = durations(MOSTRA)
        ref = list(emolip.synthesize(phonemes, db=self.db, lang=self.it))
        results, errors = [], []

        def work():
            try:
                for _ in range(5):
                    results.append(list(emolip.synthesize(phonemes, db=self.db, lang=self.it)))
            except Exception as e:  # reported below
                errors.append(e)

        threads = [threading.Thread(target=work) for _ in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(errors, [])
        self.assertEqual(len(results), 20)
        self.assertTrue(all(r == ref for r in results))

    def test_phoneme_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "mostra.segs")
            with open(path, "w") as f:
                f.write("#\n" + "".join("%.4f 100 %s\n" % (e, s) for s, e in MOSTRA))
            frames = emolip.synthesize(path)
            again = emolip.synthesize(emolip.readers.read(path))
        self.assertEqual(list(frames), list(again))
        self.assertEqual(len(frames), len(emolip.synthesize(durations(MOSTRA))))

    def test_writers(self):
        frames = emolip.synthesize(durations(MAMMA))
        csv = frames.to_csv().splitlines()
        self.assertEqual(csv[0], "time,ULH,LLH,JAW,LW,UP,LP,LC")
        self.assertEqual(len(csv), len(frames) + 1)
        fap = frames.to_fap("mamma", 25).splitlines()
        self.assertEqual(fap[0].split()[:2], ["2.1", "mamma"])
        self.assertEqual(len(fap), 1 + 2 * len(frames))

    def test_writers_in_blocks_match_one_frame_at_a_time(self):
        # to_fap and to_csv format blocks (emolip_format_frames); the text is
        # that of emolip_format_frame frame by frame, past one buffer (64 KiB)
        import ctypes
        from emolip import _ffi
        from emolip._support import lib
        frames = emolip.synthesize(durations(MAMMA))
        many = emolip.FrameList(list(frames) * 12, fps=frames.fps)
        L = lib()

        def one_by_one(fmt):
            buf, n, out = ctypes.create_string_buffer(4096), ctypes.c_size_t(), []
            for f in many:
                self.assertEqual(L.emolip_format_frame(fmt, ctypes.byref(f._to_c()), buf,
                                                       len(buf), ctypes.byref(n)), 0)
                out.append(buf.value.decode("ascii"))
            return "".join(out)

        fap = many.to_fap("mamma", 25)
        self.assertGreater(len(fap), 1 << 16)
        self.assertEqual(fap.split("\n", 1)[1], one_by_one(_ffi.EMOLIP_FORMAT_FAP))
        csv = many.to_csv()
        self.assertEqual(csv.split("\n", 1)[1], one_by_one(_ffi.EMOLIP_FORMAT_CSV))
        self.assertEqual(emolip.format_csv([]), "time,ULH,LLH,JAW,LW,UP,LP,LC\n")
        # a refused frame names its index, as the CLI does
        bad = list(frames)
        bad[7] = bad[7]._replace(mask=(1,) + tuple(bad[7].mask[1:]))
        with self.assertRaises(emolip.EmolipError) as e:
            emolip.format_fap(bad, "mamma", 25)
        self.assertEqual(e.exception.status, emolip.Status.ERR_ARG)
        self.assertIn("frame 7:", str(e.exception))
        nan = list(frames)
        nan[3] = nan[3]._replace(time=float("nan"))
        with self.assertRaises(emolip.EmolipError) as e:
            emolip.format_csv(nan)
        self.assertEqual(e.exception.status, emolip.Status.ERR_RANGE)

    def test_fap_header_takes_the_frames_rate(self):
        for fps in (25, 30, 50, 60):
            frames = emolip.synthesize(durations(MAMMA), fps=fps)
            self.assertEqual(frames.fps, fps)
            head = frames.to_fap("mamma").splitlines()[0].split()
            self.assertEqual(head, ["2.1", "mamma", str(fps), str(len(frames))])
            # a plain list of frames: the rate read from their times
            head = emolip.format_fap(list(frames), "mamma").splitlines()[0].split()
            self.assertEqual(head[2], str(fps))
        with emolip.Session(self.db, self.it) as s:
            s.set_fps(29.97)
            s.push_many(durations(MAMMA))
            s.finish()
            odd = emolip.FrameList(s.frames(), fps=s.fps)
        with self.assertRaises(emolip.EmolipError):
            odd.to_fap()

    def test_frames_count_faps_by_number(self):
        f = emolip.synthesize(durations(MAMMA))[20]
        self.assertEqual(f.fap_value(5), f.fap[4])
        self.assertIsNone(f.fap_value(1))   # FAP 1 (visemes) is never driven
        with self.assertRaises(emolip.EmolipError):
            f.fap_value(0)
        self.assertAlmostEqual(f.opening, f.lip.ULH + f.lip.LLH)

    def test_the_library_finds_the_data(self):
        d = emolip.data_dir()
        self.assertTrue(os.path.isfile(os.path.join(d, "default.emodb"))
                        or os.path.isfile(os.path.join(d, "data", "default.emodb")), d)
        self.assertEqual(emolip.data_path()[-1], d)
        self.assertEqual(emolip.Language("EN").name, "en")
        self.assertEqual(emolip.Rig("ARKit").name, "arkit")
        self.assertEqual(emolip.Emotion.named("Light-Joy").name, "light-joy")
        with self.assertRaises(emolip.EmolipError) as cm:
            emolip.Language("xx")
        self.assertIn("searched:", str(cm.exception))

    def test_settings_table(self):
        p = {x.name: x for x in emolip.params() if x.id < 100}
        self.assertEqual(p["fps"].min, 1)
        self.assertEqual(p["fps"].max, 1000)
        self.assertEqual(p["tension"].names, {"light": -1, "normal": 0, "strong": 1})
        self.assertIn("medium", p["tension"].aliases)
        self.assertEqual(p["rate"].parse("auto"), 0)
        self.assertIsNone(p["fapu-mns0"].default)
        # the names people guess, in any case
        s = emolip.Session(self.db, self.it, tension="Medium", articulation="normal")
        self.assertEqual(s.get("TENSION"), 0)
        s.set_tension("STRONG")
        with self.assertRaises(emolip.EmolipError):
            s.set_tension("loud")
        with self.assertRaises(emolip.EmolipError):
            s.set_tension(2)

    def test_numpy(self):
        try:
            import numpy  # noqa: F401
        except ImportError:
            frames = emolip.synthesize(durations(MAMMA))
            with self.assertRaises(ImportError):
                frames.as_numpy()
            self.skipTest("numpy is not installed (optional)")
        frames = emolip.synthesize(durations(MAMMA))
        arrays = frames.as_numpy()
        self.assertEqual(arrays["lip"].shape, (len(frames), 7))
        self.assertEqual(arrays["fap"].shape, (len(frames), 68))
        self.assertEqual(arrays["fap"][5].tolist(), list(frames[5].fap))
        self.assertEqual(frames[5].as_numpy()["lip"].tolist(), list(frames[5].lip))


class ChangeWhileSpeakingTest(unittest.TestCase):
    """Settings that change between pushes."""

    @classmethod
    def setUpClass(cls):
        cls.db = emolip.Database()
        cls.it = emolip.Language("it")

    def test_change_between_pushes(self):
        ph = durations(MOSTRA)
        with emolip.Session(self.db, self.it, info=True) as s:
            s.push_many(ph[:4])
            s.change("joy", tension="strong", transition=0)
            with self.assertRaises(emolip.EmolipError) as cm:
                s._set(_ffi.EMOLIP_PARAM_FPS, 50.0, "fps")
            self.assertEqual(cm.exception.status, emolip.Status.ERR_STATE)
            self.assertIn("whole utterance", cm.exception.message)
            s.push_many(ph[4:])
            s.finish()
            frames = list(s)
            infos = s.infos()
            self.assertEqual(s.changes, 1)
        before = [i.settings for i in infos if i.index < 4]
        after = [i.settings for i in infos if i.index >= 4]
        self.assertTrue(all(x.weights("LC") == {"neutral": 1.0} and x.change == 0
                            for x in before))
        self.assertTrue(all(x.weights("LC") == {"joy": 1.0} and x.tension == 1.0 and
                            x.weight == 1.0 and x.change == 1 for x in after))
        plain = emolip.synthesize(ph)
        self.assertEqual(frames[:8], plain[:8])
        self.assertNotEqual(frames[20:25], plain[20:25])

    def test_blend_and_intensity(self):
        ph = durations(MOSTRA)
        with emolip.Session(self.db, self.it, info=True, transition=0.5) as s:
            self.assertEqual(s.get("TRANSITION"), 0.5)
            s.push_many(ph[:4])
            s.set_emotion("joy", intensity=0.5)
            s.push_many(ph[4:])
            s.finish()
            list(s)
            after = [i.settings for i in s.infos() if i.index >= 4]
        self.assertTrue(0 < after[0].weight < after[-1].weight <= 1)
        self.assertAlmostEqual(after[-1].weights("LC")["joy"], 0.5 * after[-1].weight)
        with self.assertRaises(emolip.EmolipError):
            emolip.Session(self.db, self.it).set_emotion("joy", intensity=1.5)

    def test_synthesize_with_spans(self):
        ph = durations(MOSTRA)
        plain = emolip.synthesize(ph)
        joy = emolip.synthesize(ph, emotion="joy")
        spans = emolip.synthesize(ph, spans=[(0.54, 9, "joy")])
        self.assertEqual(spans[:8], plain[:8])
        self.assertNotEqual(spans, joy)
        self.assertEqual(emolip.synthesize(ph, spans=[emolip.Span(0, 9, "joy")]), joy)
        self.assertEqual(spans, emolip.synthesize(
            ph, spans=[{"start": 0.54, "end": 9, "emotion": "joy"}]))
        tense = emolip.synthesize(ph, spans=[emolip.Span(0.3, 0.7, tension="strong")],
                                  transition=0)
        self.assertNotEqual(tense, plain)
        self.assertEqual(tense[0], plain[0])  # at rest


class LoaderTest(unittest.TestCase):
    """Importing the package without a library fails at once, saying where it
    looked and what to do."""

    def _import(self, pkg_parent, env):
        import subprocess
        import sys
        return subprocess.run([sys.executable, "-c", "import emolip"], cwd=pkg_parent, env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True)

    def test_import_fails_with_what_was_tried_and_the_fix(self):
        import ctypes.util
        import shutil
        if ctypes.util.find_library("emolip"):
            self.skipTest("a libemolip is installed on the system's library path")
        env = {k: v for k, v in os.environ.items() if k not in ("EMOLIP_LIBRARY", "PYTHONPATH")}
        with tempfile.TemporaryDirectory() as d:
            shutil.copytree(os.path.join(ROOT, "bindings", "python", "emolip"),
                            os.path.join(d, "emolip"),
                            ignore=shutil.ignore_patterns("__pycache__"))
            proc = self._import(d, env)
            self.assertNotEqual(proc.returncode, 0)
            self.assertIn("ImportError: emolip: cannot find the emolip library", proc.stderr)
            self.assertIn("tried: $EMOLIP_LIBRARY (not set)", proc.stderr)
            self.assertIn("To fix:", proc.stderr)
            self.assertIn("set EMOLIP_LIBRARY", proc.stderr)
            env["EMOLIP_LIBRARY"] = os.path.join(d, "nowhere", "libemolip.so")
            proc = self._import(d, env)
            self.assertIn("EMOLIP_LIBRARY=%s: no such file" % env["EMOLIP_LIBRARY"], proc.stderr)

    def test_the_package_in_the_source_tree_finds_the_build(self):
        from emolip import _loader
        root = _loader.source_root()
        self.assertEqual(os.path.realpath(root), os.path.realpath(ROOT))
        where = [how for _path, how in _loader.library_candidates()]
        self.assertIn("the source tree's build directory", where)


class ReadmeTest(unittest.TestCase):
    def test_the_readme_snippets_run(self):
        import contextlib
        import io
        import re
        with open(os.path.join(ROOT, "bindings", "python", "README.md"), encoding="utf-8") as f:
            blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
        self.assertGreaterEqual(len(blocks), 3)
        here = os.getcwd()
        os.chdir(ROOT)
        try:
            with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()) as out:
                warnings.simplefilter("ignore", emolip.FallbackWarning)
                exec(compile("\n".join(blocks), "README.md", "exec"), {})
        finally:
            os.chdir(here)
        self.assertIn("final", out.getvalue())


if __name__ == "__main__":
    unittest.main()
