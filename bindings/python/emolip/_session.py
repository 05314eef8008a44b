"""Sessions: phonemes in, frames out."""

import ctypes
import math
import os
import struct
import warnings
from dataclasses import dataclass
from typing import Dict, NamedTuple, Optional, Tuple

from . import _ffi
from ._model import NEMOTIONS, NLIPS, Database, Emotion, Language, as_emotion, choose_lang
from ._params import parse_value
from ._support import (EMOTIONS, KINDS, LIPS, SOURCES, Cache, EmolipError, FallbackWarning,
                       Status, decode, encode, lib, status_text)
from .readers import as_phonemes

__all__ = ["Session", "Frame", "Lips", "PhonemeInfo", "PhonemeSettings", "FrameList",
           "Span", "synthesize", "format_csv", "format_fap"]

NFAPS = _ffi.EMOLIP_NFAPS
_P = _ffi.emolip_param
_C = _ffi.emolip_counter

_PARAMS = {"tension": _P.EMOLIP_PARAM_TENSION, "articulation": _P.EMOLIP_PARAM_ARTICULATION}


class Lips(NamedTuple):
    """The seven labial parameters of a frame, in mm from the rest position."""
    ULH: float  # upper lip height: + raised (mouth opens)
    LLH: float  # lower lip height: + lowered (mouth opens)
    JAW: float  # jaw opening: + lowered
    LW: float   # lip width: + corners apart
    UP: float   # upper lip protrusion: + forward
    LP: float   # lower lip protrusion: + forward
    LC: float   # lip corners: + raised

    @property
    def opening(self):
        """Lip opening ULH + LLH, the measure of the paper's figures."""
        return self.ULH + self.LLH


assert Lips._fields == LIPS, "Lips must follow the header's emolip_lip order"


def _numpy():
    try:
        import numpy
    except ImportError:
        raise ImportError("as_numpy() needs numpy, which is not installed; the frames "
                          "themselves are plain Python data") from None
    return numpy


class Frame(NamedTuple):
    """One animation frame.

    index: frame number from 0; time: seconds (index / fps); phoneme: the
    push-order number of the phoneme sounding at time, or None; lip: the
    seven labial parameters (a :class:`Lips`, mm); fap: the 68 FAP values
    as the C struct holds them, FAP n at fap[n - 1] (FAP units); mask: 68
    flags, mask[n - 1] = 1 where the engine drives FAP n.

    Indexing, as in C and Rust: the arrays count from 0, so FAP n is at
    n - 1 (``f.fap[n - 1]``, Rust ``f.faps()[n - 1]``); FAP numbers count
    from 1, and :meth:`fap_value` takes the number (Rust ``f.fap_value(n)``).
    """
    index: int
    time: float
    phoneme: Optional[int]
    lip: Lips
    fap: Tuple[int, ...]
    mask: Tuple[int, ...]

    def fap_value(self, n):
        """FAP number n (1 .. 68) if the engine drives it, else None (Rust
        ``Frame::fap_value``)."""
        if not 1 <= n <= NFAPS:
            raise EmolipError(Status.ERR_RANGE, "FAP %r: FAPs are numbered 1 to %d" % (n, NFAPS))
        return self.fap[n - 1] if self.mask[n - 1] else None

    @property
    def opening(self):
        """Lip opening ULH + LLH, mm (Rust ``Frame::opening``)."""
        return self.lip.opening

    def as_numpy(self):
        """This frame as numpy arrays: a dict of index, time, phoneme (-1 for
        none), lip (7,) in LIPS order, fap (68,) and mask (68,) with FAP n at
        n - 1, and each labial parameter by name ('ULH' ... 'LC', 'opening').
        Needs numpy."""
        np = _numpy()
        out = {"index": self.index, "time": self.time,
               "phoneme": -1 if self.phoneme is None else self.phoneme,
               "lip": np.array(self.lip, dtype=np.float64),
               "fap": np.array(self.fap, dtype=np.int32),
               "mask": np.array(self.mask, dtype=np.uint8)}
        for i, name in enumerate(LIPS):
            out[name] = float(self.lip[i])
        out["opening"] = self.lip.opening
        return out

    def _to_c(self):
        fr = _ffi.emolip_frame()
        fr.index, fr.time = self.index, self.time
        fr.phoneme = -1 if self.phoneme is None else self.phoneme
        fr.lip[:] = self.lip
        fr.fap[:] = self.fap
        fr.mask[:] = self.mask
        return fr


class FrameList(list):
    """A list of Frames with column views. ``fps`` is the frame rate they
    were made at (None when not known: it is then read from the frames'
    times)."""

    def __init__(self, frames=(), fps=None):
        super().__init__(frames)
        self.fps = None if fps is None else float(fps)

    def frame_rate(self):
        """The frames' rate: ``fps`` when known, else from their times (frame
        i is at i / fps); None for fewer than two frames of unknown rate."""
        if self.fps is not None:
            return self.fps
        for f in self:
            if f.index > 0 and f.time > 0:
                return f.index / f.time
        return None

    @property
    def times(self):
        return [f.time for f in self]

    def lip(self, name):
        """One labial parameter over time ('ULH' ... 'LC', or 'opening' for ULH + LLH)."""
        if name == "opening":
            return [f.lip.opening for f in self]
        i = LIPS.index(name.upper())
        return [f.lip[i] for f in self]

    def as_numpy(self):
        """The frames as numpy arrays: a dict of index (n,), time (n,),
        phoneme (n,; -1 for none), lip (n, 7) with its columns in LIPS order,
        fap (n, 68) and mask (n, 68) with FAP n in column n - 1, and each
        labial parameter as a named column: 'ULH' ... 'LC' (n,) and
        'opening' (n,). Needs numpy."""
        np = _numpy()
        lip = np.array([f.lip for f in self], dtype=np.float64).reshape(-1, NLIPS)
        out = {"index": np.array([f.index for f in self], dtype=np.int64),
               "time": np.array([f.time for f in self], dtype=np.float64),
               "phoneme": np.array([-1 if f.phoneme is None else f.phoneme for f in self],
                                   dtype=np.int64),
               "lip": lip,
               "fap": np.array([f.fap for f in self], dtype=np.int32).reshape(-1, NFAPS),
               "mask": np.array([f.mask for f in self], dtype=np.uint8).reshape(-1, NFAPS)}
        for i, name in enumerate(LIPS):
            out[name] = lip[:, i]
        out["opening"] = lip[:, 0] + lip[:, 1]
        return out

    def to_csv(self):
        """The frames as the library's CSV text (time,ULH,...,LC)."""
        return format_csv(self)

    def to_fap(self, name="emolip", fps=None):
        """The frames as an ASCII MPEG-4 .fap 2.1 file's text, at their own
        frame rate (fps: None reads it from the frames; a .fap file takes a
        whole number of frames per second)."""
        return format_fap(self, name=name, fps=fps)


@dataclass(frozen=True)
class PhonemeSettings:
    """The settings a phoneme's targets used (Session.infos(), the library's
    emolip_session_pull_info_v2): inside a transition, the blend at the
    middle of the phoneme.

    change: the number of the setting change the phoneme was pushed under
    (0: the settings at the start of the utterance); emotion: the emotion
    matrix in force, 7 rows (recorded emotions) of 7 weights (labial
    parameters); tension, articulation: in force; rate: the rate override
    given for it (None: from the durations); ratio: the duration ratio the
    speech rate used; weight: the share of the phoneme's own settings in the
    blend (1 once their transition is complete).
    """
    change: int
    emotion: Tuple[Tuple[float, ...], ...]
    tension: float
    articulation: float
    rate: Optional[float]
    ratio: float
    weight: float

    def weights(self, lip="ULH"):
        """The emotion weights of one labial parameter as {recorded emotion:
        weight}, zeros left out."""
        c = LIPS.index(lip.upper())
        return {EMOTIONS[r]: self.emotion[r][c] for r in range(NEMOTIONS)
                if self.emotion[r][c]}


@dataclass(frozen=True)
class PhonemeInfo:
    """What the model made of one phoneme (Session(info=True), Session.infos()).

    targets maps each labial parameter to its target points as (time in
    seconds from the start of the utterance, value in mm); k maps each
    parameter to the weight of the first vowel context for a consonant (None
    for vowels and pauses).
    """
    index: int
    symbol: str
    start: float
    duration: float
    kind: str                          # 'pause', 'vowel' or 'consonant'
    source: str                        # 'table', 'nearest' or 'unknown'
    visemes: Tuple[str, ...]           # database visemes used
    stressed: bool
    context: Tuple[Optional[str], ...]  # consonant: vowel visemes before and after
    k: Optional[Dict[str, float]]
    rate_factor: float
    targets: Dict[str, Tuple[Tuple[float, float], ...]]
    settings: Optional[PhonemeSettings] = None

    @property
    def fallback(self):
        """True when the viseme is not the one the table names (nearest or default entry)."""
        return self.source != "table"


def _struct_format(cls):
    """A struct module format reading one ctypes Structure, and the slice of
    the unpacked tuple for each field, derived from its _fields_ and offsets."""
    codes = {ctypes.c_int64: "q", ctypes.c_double: "d", ctypes.c_int32: "i",
             ctypes.c_uint8: "B", ctypes.c_char: "c", ctypes.c_float: "f",
             ctypes.c_uint32: "I", ctypes.c_int16: "h", ctypes.c_uint16: "H",
             ctypes.c_int8: "b", ctypes.c_uint64: "Q"}
    fmt, pos, slices, n = "=", 0, {}, 0
    for name, ctype in cls._fields_:
        off = getattr(cls, name).offset
        if off < pos:
            raise TypeError("overlapping field %s" % name)
        if off > pos:
            fmt += "%dx" % (off - pos)
        count, base = 1, ctype
        while hasattr(base, "_length_"):
            count *= base._length_
            base = base._type_
        code = codes.get(base)
        if code is None:
            raise TypeError("no struct code for field %s" % name)
        fmt += "%d%s" % (count, code)
        slices[name] = slice(n, n + count) if hasattr(ctype, "_length_") else n
        n += count
        pos = off + ctypes.sizeof(ctype)
    fmt += "%dx" % (ctypes.sizeof(cls) - pos) if ctypes.sizeof(cls) > pos else ""
    if struct.calcsize(fmt) != ctypes.sizeof(cls):
        raise TypeError("struct format %s does not cover %s" % (fmt, cls.__name__))
    return struct.Struct(fmt), slices


_FRAME, _FS = _struct_format(_ffi.emolip_frame)


def _frames_from_buffer(buf, count):
    """count emolip_frame from a ctypes array -> Frames, unpacked in one go."""
    raw = memoryview(buf).cast("B")[:count * _FRAME.size]
    si, st, sp, sl, sf, sm = (_FS["index"], _FS["time"], _FS["phoneme"], _FS["lip"],
                              _FS["fap"], _FS["mask"])
    out = []
    for t in _FRAME.iter_unpack(raw):
        ph = t[sp]
        out.append(Frame(t[si], t[st], None if ph < 0 else ph, Lips(*t[sl]), t[sf], t[sm]))
    return out


def frames_to_c(frames):
    """Frames (or anything with their fields) -> a ctypes array of
    emolip_frame, packed in one go (for the rig functions)."""
    frames = list(frames)
    buf = (_ffi.emolip_frame * len(frames))()
    raw = memoryview(buf).cast("B")
    size, pack = _FRAME.size, _FRAME.pack_into
    reserved = (0,) * len(_ffi.emolip_frame().reserved)
    for i, f in enumerate(frames):
        pack(raw, i * size, f.index, f.time, -1 if f.phoneme is None else f.phoneme,
             *f.lip, *f.fap, *f.mask, *reserved)
    return buf


def _level(what, value):
    """A qualifier level: a number from -1 to 1 or a name in any case (the
    library's settings table: light normal strong, hypo medium hyper, and the
    names people guess, such as medium or neutral)."""
    return parse_value(_PARAMS[what], value)


def _stress(stress):
    if stress is None:
        return _ffi.EMOLIP_STRESS_AUTO
    if isinstance(stress, bool):
        return _ffi.EMOLIP_STRESS_YES if stress else _ffi.EMOLIP_STRESS_NO
    if stress in (_ffi.EMOLIP_STRESS_AUTO, _ffi.EMOLIP_STRESS_NO, _ffi.EMOLIP_STRESS_YES):
        return int(stress)
    raise EmolipError(Status.ERR_ARG, "stress %r: give None (as the table says), True or False"
                      % (stress,))


class Session:
    """One utterance stream: push phonemes in, iterate frames out.

    ``db`` is a Database (None: the default database), ``lang`` a Language or
    the name of a shipped table ("it", "en", "fr"). Settings: ``fps``;
    ``emotion`` (a recorded emotion's name, a shipped matrix's name such as
    "light-joy", a matrix file, or an Emotion); ``tension`` (-1 light .. 0
    normal .. 1 strong, or those words); ``articulation`` (-1 hypo .. 0 medium
    .. 1 hyper, or those words); ``rate`` (None: from the durations; r: r times
    the reference rate); ``lead`` (seconds by which the lips lead the sound,
    0 .. 0.2; None: the database's ``lead`` rule); ``fapu`` ((MNS0, MW0, ENS0) in mm; None: the
    database's); ``coarticulation`` and ``correlation`` (the model's rules,
    on by default); ``info`` (keep what the model made of each phoneme for
    :meth:`infos`); ``transition`` (seconds over which a change of the
    emotion, tension, articulation or rate blends in; None: the library's
    default, 0.25 s).

    Fallbacks: each symbol the table does not list gives one
    :class:`FallbackWarning` (the first time it is pushed); the nearest-viseme
    fallbacks that tables use by design (English ng, Italian j) warn only
    with ``warn_nearest=True``, as the command line's ``-v``.

    The emotion, tension, articulation and rate may change between pushes
    (:meth:`change`, :meth:`set_emotion` ...), as an agent's emotion changes
    within a sentence: the change holds from the next pushed phoneme on and
    is blended in over the transition. The other settings hold for the
    whole utterance.

    The session keeps its database and language table alive. It belongs to
    one thread at a time; the database and table may be shared.

    Iterating a session yields the frames that are ready and stops when it
    needs more input (push more, or finish) or when the utterance has ended.
    """

    def __init__(self, db=None, lang="it", *, fps=25, emotion=None, tension=0.0,
                 articulation=0.0, rate=None, lead=None, fapu=None, coarticulation=True,
                 correlation=True, info=False, block=128, transition=None,
                 warn_nearest=False):
        self._lib = L = lib()
        self._ptr = None
        self.db = db if isinstance(db, Database) else (_default_db() if db is None
                                                       else Database(db))
        self.lang = lang if isinstance(lang, Language) else _named_language(lang)
        ptr = ctypes.POINTER(_ffi.emolip_session)()
        status = L.emolip_session_new(ctypes.byref(ptr), self.db._ptr, self.lang._ptr)
        if status < 0:
            raise EmolipError(status, "cannot create a session")
        self._ptr = ptr
        self._block = max(1, int(block))
        self._buf = (_ffi.emolip_frame * self._block)()
        self._count = ctypes.c_size_t()
        self._done = False
        self.warn_nearest = bool(warn_nearest)
        self._warned = set()
        self.emotion = as_emotion(emotion)
        self._check(L.emolip_session_set_emotion(ptr, self.emotion._ptr), "emotion")
        self._set(_P.EMOLIP_PARAM_FPS, float(fps), "fps")
        self._set(_P.EMOLIP_PARAM_TENSION, _level("tension", tension), "tension")
        self._set(_P.EMOLIP_PARAM_ARTICULATION, _level("articulation", articulation),
                  "articulation")
        self._set(_P.EMOLIP_PARAM_RATE, 0.0 if rate is None else float(rate), "rate")
        self._set(_P.EMOLIP_PARAM_LEAD, -1.0 if lead is None else float(lead), "lead")
        if fapu is not None:
            mns0, mw0, ens0 = fapu
            self._set(_P.EMOLIP_PARAM_FAPU_MNS0, float(mns0), "fapu MNS0")
            self._set(_P.EMOLIP_PARAM_FAPU_MW0, float(mw0), "fapu MW0")
            self._set(_P.EMOLIP_PARAM_FAPU_ENS0, float(ens0), "fapu ENS0")
        self._set(_P.EMOLIP_PARAM_COARTICULATION, 1.0 if coarticulation else 0.0,
                  "coarticulation")
        self._set(_P.EMOLIP_PARAM_CORRELATION, 1.0 if correlation else 0.0, "correlation")
        self._set(_P.EMOLIP_PARAM_INFO, 1.0 if info else 0.0, "info")
        self.info = bool(info)
        if transition is not None:
            self.set_transition(transition)

    # ---- plumbing ----

    def _handle(self):
        if not self._ptr:
            raise EmolipError(Status.ERR_STATE, "the session is closed")
        return self._ptr

    def _check(self, status, what=None):
        if status >= 0:
            return status
        text = decode(self._lib.emolip_session_last_error(self._ptr)) if self._ptr else ""
        if not text:  # the library's text names the phoneme or setting itself
            text = "%s: %s" % (what, status_text(status)) if what else status_text(status)
        raise EmolipError(status, text)

    def _set(self, param, value, what):
        status = self._lib.emolip_session_set(self._handle(), param, value)
        if status < 0:
            self._check(status, "%s = %r" % (what, value))

    def _fallbacks(self):
        p = self._ptr
        return (self._lib.emolip_session_counter(p, _C.EMOLIP_COUNT_UNKNOWN),
                self._lib.emolip_session_counter(p, _C.EMOLIP_COUNT_NEAREST))

    def _warn_fallbacks(self, before, symbols, first_index):
        """One FallbackWarning per symbol that fell back, the first time it
        does: every unknown symbol, and with warn_nearest the nearest-viseme
        ones. symbols are those just pushed (bytes), the first of them
        phoneme number first_index."""
        unknown, nearest = self._fallbacks()
        if unknown == before[0] and not (self.warn_nearest and nearest > before[1]):
            return
        for i, sym in enumerate(symbols):
            if sym in self._warned:
                continue
            lk = self.lang.lookup(sym, self.db)
            if lk.source == "unknown":
                text = "phoneme %d '%s' is not in table '%s': using '%s'" % (
                    first_index + i, decode(sym), self.lang.name,
                    "+".join(lk.visemes) or "pause")
            elif lk.source == "nearest" and self.warn_nearest:
                text = "phoneme %d '%s': no exact viseme in database '%s': nearest '%s'" % (
                    first_index + i, decode(sym), self.db.name, "+".join(lk.visemes))
            else:
                continue
            self._warned.add(sym)
            warnings.warn(FallbackWarning(text), stacklevel=3)

    def _symbol(self, symbol):
        if symbol == "" or symbol is None:
            return encode(self.lang.pause_symbol(self.db), "symbol")
        return encode(symbol, "symbol")

    # ---- settings and state ----

    def get(self, param):
        """The value of a setting, by its name without the EMOLIP_PARAM_ prefix
        ('FPS', 'TENSION' ...) or number."""
        if isinstance(param, str):
            param = getattr(_P, "EMOLIP_PARAM_" + param.upper())
        value = ctypes.c_double()
        self._check(self._lib.emolip_session_get(self._handle(), int(param),
                                                 ctypes.byref(value)))
        return value.value

    @property
    def fps(self):
        """Frames per second (Rust ``Session::fps``)."""
        return self.get(_P.EMOLIP_PARAM_FPS)

    def set_fps(self, fps):
        """Frames per second, 1 to 1000, before the first push (Rust
        ``Session::set_fps``). Any rate: the frames sample the curves, so a
        peak between two frames is lost at a low rate (docs/MODEL.md)."""
        self._set(_P.EMOLIP_PARAM_FPS, float(fps), "fps")
    def counter(self, name):
        """A counter: 'phonemes', 'frames', 'nearest', 'unknown', 'pending',
        'total_frames' (None until the utterance is finished)."""
        which = getattr(_C, "EMOLIP_COUNT_" + name.upper())
        value = self._lib.emolip_session_counter(self._handle(), which)
        if name.lower() == "total_frames" and value < 0:
            return None
        return value

    @property
    def last_warning(self):
        """The text of the last fallback warning, or ''."""
        return decode(self._lib.emolip_session_last_warning(self._handle()))

    @property
    def done(self):
        """True once every frame of a finished utterance has been pulled."""
        return self._done

    # ---- settings that change while the agent speaks ----

    def set_emotion(self, emotion, intensity=1.0):
        """The emotion from the next pushed phoneme on: a name, a matrix file,
        an id or an Emotion; intensity (0 to 1) mixes it with neutral."""
        e = as_emotion(emotion)
        intensity = float(intensity)
        if not 0.0 <= intensity <= 1.0:
            raise EmolipError(Status.ERR_RANGE, "intensity %r: give a number from 0 to 1"
                              % (intensity,))
        if intensity < 1.0:
            rows = [[w * intensity for w in row] for row in e.matrix]
            rows[0] = [w + (1.0 - intensity) for w in rows[0]]
            e = Emotion.from_matrix(rows, name="%s %.0f%%" % (e.name, intensity * 100))
        self._check(self._lib.emolip_session_set_emotion(self._handle(), e._ptr),
                    "emotion %s" % e.name)
        self.emotion = e

    def set_tension(self, tension):
        """Tension from the next pushed phoneme on (-1 light .. 1 strong, or a word)."""
        self._set(_P.EMOLIP_PARAM_TENSION, _level("tension", tension), "tension")

    def set_articulation(self, articulation):
        """Articulation from the next pushed phoneme on (-1 hypo .. 1 hyper, or a word)."""
        self._set(_P.EMOLIP_PARAM_ARTICULATION, _level("articulation", articulation),
                  "articulation")

    def set_rate(self, rate):
        """The rate override from the next pushed phoneme on (None: from the durations)."""
        self._set(_P.EMOLIP_PARAM_RATE, 0.0 if rate is None else float(rate), "rate")

    def set_transition(self, seconds):
        """How long the changes made from now on take to blend in (0 to 10 s)."""
        self._set(_P.EMOLIP_PARAM_TRANSITION, float(seconds), "transition")

    def change(self, emotion=None, *, intensity=1.0, tension=None, articulation=None,
               rate=None, transition=None):
        """Changes what is given (None: left as it is) from the next pushed
        phoneme on; the changes between two pushes make one."""
        if transition is not None:
            self.set_transition(transition)
        if emotion is not None:
            self.set_emotion(emotion, intensity)
        if tension is not None:
            self.set_tension(tension)
        if articulation is not None:
            self.set_articulation(articulation)
        if rate is not None:
            self.set_rate(rate if rate != "auto" else None)

    @property
    def changes(self):
        """The setting changes made in this utterance after its first push."""
        return self._lib.emolip_session_counter(self._handle(), _C.EMOLIP_COUNT_CHANGES)

    # ---- input ----

    def push(self, symbol, duration, stress=None):
        """Pushes one phoneme: its symbol in the table's phone set ('' for a
        silence), its duration in seconds, and its stress (None: as the table
        says, a1 or AH1; True or False to force it). An unknown symbol is not
        an error: it falls back, with a FallbackWarning."""
        p = self._handle()
        before = self._fallbacks()
        first = self._lib.emolip_session_counter(p, _C.EMOLIP_COUNT_PHONEMES)
        sym = self._symbol(symbol)
        self._check(self._lib.emolip_session_push(p, sym, float(duration), _stress(stress)),
                    "phoneme %r (%s s)" % (symbol, duration))
        self._warn_fallbacks(before, [sym], first)

    def push_many(self, phonemes):
        """Pushes phonemes in one call: an iterable of Phoneme, (symbol,
        duration) or (symbol, duration, stress). Returns how many were pushed."""
        p = self._handle()
        items = as_phonemes(phonemes)
        if not items:
            return 0
        arr = (_ffi.emolip_phoneme * len(items))()
        keep = []
        for i, ph in enumerate(items):
            sym = self._symbol(ph.symbol)
            keep.append(sym)
            arr[i].symbol = sym
            arr[i].duration = float(ph.duration)
            arr[i].stress = _stress(ph.stress)
        accepted = ctypes.c_size_t()
        before = self._fallbacks()
        first = self._lib.emolip_session_counter(p, _C.EMOLIP_COUNT_PHONEMES)
        status = self._lib.emolip_session_push_n(p, arr, len(items), ctypes.byref(accepted))
        self._warn_fallbacks(before, keep[:accepted.value], first)
        if status < 0:
            bad = items[accepted.value] if accepted.value < len(items) else None
            self._check(status, "phoneme %d %r (%s s)" % (accepted.value, bad.symbol,
                                                          bad.duration) if bad else None)
        return accepted.value

    def finish(self):
        """Ends the utterance: every remaining frame becomes available."""
        self._check(self._lib.emolip_session_finish(self._handle()), "finish")

    def reset(self):
        """Starts a new utterance with the same settings."""
        self._check(self._lib.emolip_session_reset(self._handle()), "reset")
        self._done = False

    # ---- output ----

    def pull_block(self):
        """The next block of ready frames (a list, at most `block` long);
        [] when more input is needed or the utterance has ended."""
        p = self._handle()
        status = self._lib.emolip_session_pull_n(p, self._buf, self._block,
                                                 ctypes.byref(self._count))
        if status == _ffi.EMOLIP_OK:
            return _frames_from_buffer(self._buf, self._count.value)
        if status == _ffi.EMOLIP_DONE:
            self._done = True
            return []
        if status == _ffi.EMOLIP_AGAIN:
            return []
        self._check(status, "pull")
        return []

    def pull(self):
        """The next ready frame, or None (more input needed, or the end)."""
        fr = _ffi.emolip_frame()
        status = self._lib.emolip_session_pull(self._handle(), ctypes.byref(fr))
        if status == _ffi.EMOLIP_OK:
            return _frames_from_buffer(fr, 1)[0]
        if status == _ffi.EMOLIP_DONE:
            self._done = True
        elif status != _ffi.EMOLIP_AGAIN:
            self._check(status, "pull")
        return None

    def frames(self):
        """Yields the frames that are ready now, a block at a time from the library."""
        while True:
            block = self.pull_block()
            if not block:
                return
            yield from block

    __iter__ = frames

    def infos(self):
        """What the model made of each phoneme whose targets are final, as
        PhonemeInfo objects (needs Session(info=True))."""
        if not self.info:
            raise EmolipError(Status.ERR_STATE, "create the session with info=True to "
                              "read what the model made of each phoneme")
        p = self._handle()
        out = []
        raw = _ffi.emolip_phoneme_info()
        used = _ffi.emolip_phoneme_settings()
        while True:
            status = self._lib.emolip_session_pull_info_v2(p, ctypes.byref(raw),
                                                           ctypes.byref(used))
            if status != _ffi.EMOLIP_OK:
                if status < 0:
                    self._check(status, "pull_info")
                return out
            out.append(self._info(raw, used))

    def _info(self, r, used=None):
        names = self.db.visemes

        def vis(i):
            return names[i].name if 0 <= i < len(names) else None

        kind = KINDS.get(r.kind, "?")
        k = None
        if kind == "consonant" and not all(math.isnan(x) for x in r.k):
            k = {LIPS[i]: (None if math.isnan(r.k[i]) else r.k[i]) for i in range(NLIPS)}
        n = r.ntargets
        targets = {LIPS[i]: tuple((r.target_time[i][j], r.target_value[i][j]) for j in range(n))
                   for i in range(NLIPS)}
        return PhonemeInfo(
            index=r.index, symbol=decode(r.symbol), start=r.start, duration=r.duration,
            kind=kind, source=SOURCES.get(r.source, "?"),
            visemes=tuple(vis(r.viseme[i]) for i in range(r.nvisemes)),
            stressed=bool(r.stressed), context=tuple(vis(c) for c in r.context),
            k=k, rate_factor=r.rate_factor, targets=targets,
            settings=None if used is None else PhonemeSettings(
                change=used.change,
                emotion=tuple(tuple(used.emotion[e][c] for c in range(NLIPS))
                              for e in range(NEMOTIONS)),
                tension=used.tension, articulation=used.articulation,
                rate=used.rate or None, ratio=used.ratio, weight=used.weight))

    # ---- lifetime ----

    def close(self):
        """Frees the session now (it is freed anyway when collected)."""
        if self._ptr:
            self._lib.emolip_session_free(self._ptr)
            self._ptr = None

    def __del__(self):
        if getattr(self, "_ptr", None):
            self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        if not self._ptr:
            return "<emolip.Session closed>"
        return "<emolip.Session %s/%s, %s, %g fps, %d phonemes pushed>" % (
            self.db.name, self.lang.name, self.emotion.name, self.fps,
            self.counter("phonemes"))


_defaults = Cache()


def _default_db():
    return _defaults.get(("db",), Database)


def _named_language(name):
    key = os.fspath(name)
    return _defaults.get(("lang", key), lambda: Language(key))


class Span(NamedTuple):
    """A stretch of an utterance with its own emotion or qualifiers, from
    start to end in seconds; None leaves a setting as the utterance's."""
    start: float
    end: float
    emotion: object = None        # a name, an id, a matrix file or an Emotion
    intensity: float = 1.0        # 0 .. 1: the share of the emotion, the rest neutral
    tension: object = None        # -1 .. 1 or a word
    articulation: object = None   # -1 .. 1 or a word


def _as_span(item):
    if isinstance(item, Span):
        return item
    if isinstance(item, dict):
        return Span(**item)
    return Span(*item)


def synthesize(phonemes, emotion=None, *, tension=0.0, articulation=0.0, rate=None, fps=25,
               lang="it", db=None, fapu=None, coarticulation=True, correlation=True,
               lead=None, spans=None, transition=None, warn_nearest=False):
    """Runs a whole utterance and returns its frames (a FrameList).

    phonemes: a list of Phoneme or (symbol, duration[, stress]) tuples, or the
    path of a phoneme file (Festival segments, HTK/MOCHA labels, MBROLA .pho,
    TSV, Praat TextGrid: see emolip.readers). The other arguments are those of
    Session; lang defaults to Italian, db to the shipped database. A lang
    that names a language ("en", "it", "fr", "de") takes the table of that
    language that knows most of the phonemes' symbols (choose_lang: SAMPA
    symbols read through en-sampa, IPA through en-ipa ...); a table's own
    name ("en-ipa"), a path or a Language is used as it is.

    spans: the emotion changing while the agent speaks, a list of Span (or
    (start, end, emotion[, intensity]) tuples, or dicts of Span's fields):
    each phoneme takes the span at its middle (what a span leaves as None, and
    the time outside every span, keep the settings above), blended in over
    transition seconds (None: 0.25), as ``emolip synth --emotion-track`` does.
    """
    if isinstance(phonemes, (str, os.PathLike)):
        from .readers import read
        phonemes = read(phonemes)
    spans = sorted((_as_span(x) for x in spans or ()), key=lambda x: x.start)
    if isinstance(lang, str) and not os.path.isfile(lang) and "/" not in lang and any(
            n.lower().startswith(lang.lower() + "-") for n in Language.available()):
        phonemes = as_phonemes(phonemes)
        lang = choose_lang(lang, [p.symbol for p in phonemes]).name
    with Session(db, lang, fps=fps, emotion=emotion, tension=tension,
                 articulation=articulation, rate=rate, lead=lead, fapu=fapu,
                 coarticulation=coarticulation, correlation=correlation,
                 block=256, transition=transition, warn_nearest=warn_nearest) as s:
        if not spans:
            s.push_many(phonemes)
        else:
            base = (as_emotion(emotion), 1.0, tension, articulation)
            given, t, run = base, 0.0, []
            for ph in as_phonemes(phonemes):
                mid = t + 0.5 * float(ph.duration)
                t += float(ph.duration)
                span = next((x for x in spans if x.start <= mid < x.end), None)
                want = base if span is None else (
                    base[0] if span.emotion is None else span.emotion,
                    1.0 if span.emotion is None else span.intensity,
                    base[2] if span.tension is None else span.tension,
                    base[3] if span.articulation is None else span.articulation)
                if want != given:
                    s.push_many(run)
                    run = []
                    if want[:2] != given[:2]:
                        s.set_emotion(want[0], want[1])
                    if want[2] != given[2]:
                        s.set_tension(want[2])
                    if want[3] != given[3]:
                        s.set_articulation(want[3])
                    given = want
                run.append(ph)
            s.push_many(run)
        s.finish()
        return FrameList(s.frames(), fps=s.fps)


def _format(fn, *args):
    need = ctypes.c_size_t()
    buf = ctypes.create_string_buffer(4096)
    status = fn(*args, buf, len(buf), ctypes.byref(need))
    if status == _ffi.EMOLIP_ERR_BUFFER:
        buf = ctypes.create_string_buffer(need.value + 1)
        status = fn(*args, buf, len(buf), ctypes.byref(need))
    if status < 0:
        raise EmolipError(status)
    return buf.value.decode("utf-8")


def _format_frames(fmt, frames):
    """The text of frames (emolip_format_frames): packed into C once, then
    as many whole frames a call as fill the buffer, not one call a frame."""
    L = lib()
    frames = list(frames)
    c = frames_to_c(frames)
    size = ctypes.sizeof(_ffi.emolip_frame)
    buf = ctypes.create_string_buffer(1 << 16)
    length, done = ctypes.c_size_t(), ctypes.c_size_t()
    parts, at = [], 0
    while at < len(frames):
        block = ctypes.cast(ctypes.addressof(c) + at * size, ctypes.POINTER(_ffi.emolip_frame))
        status = L.emolip_format_frames(fmt, block, len(frames) - at, buf, len(buf),
                                        ctypes.byref(length), ctypes.byref(done))
        parts.append(ctypes.string_at(buf, length.value).decode("ascii"))
        at += done.value
        if status < 0 and not (status == _ffi.EMOLIP_ERR_BUFFER and done.value > 0):
            raise EmolipError(status, "frame %d: %s" % (frames[at].index, status_text(status)))
    return "".join(parts)


def format_csv(frames):
    """Frames as the library's CSV text: header time,ULH,LLH,JAW,LW,UP,LP,LC."""
    L = lib()
    head = _format(L.emolip_format_header, _ffi.EMOLIP_FORMAT_CSV, None, 0, 0)
    return head + _format_frames(_ffi.EMOLIP_FORMAT_CSV, frames)


def format_fap(frames, name="emolip", fps=None):
    """Frames as an ASCII MPEG-4 .fap 2.1 file (name: one token of [A-Za-z0-9._-]).

    fps is the header's frame rate: None takes the frames' own (a FrameList's
    fps, else read from the frames' times; 25 for a single frame); a .fap
    file needs a whole number of frames per second."""
    L = lib()
    if fps is None:
        fps = (frames if isinstance(frames, FrameList) else FrameList(frames)).frame_rate()
    frames = list(frames)
    if fps is None:
        fps = 25
    whole = int(round(float(fps)))
    if abs(float(fps) - whole) > 1e-6 * max(1.0, whole):
        raise EmolipError(Status.ERR_ARG, "a .fap file needs a whole frame rate, not %g fps "
                          "(make the frames at a whole rate)" % float(fps))
    head = _format(L.emolip_format_header, _ffi.EMOLIP_FORMAT_FAP, encode(name, "name"),
                   whole, len(frames))
    return head + _format_frames(_ffi.EMOLIP_FORMAT_FAP, frames)

