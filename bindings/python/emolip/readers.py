"""Readers for phoneme files with durations, in pure Python (no library needed).

Formats (``format=`` names):

- ``"festival"``: Festival segments as ``utt.save.segs`` writes them: header
  lines up to a line ``#``, then ``END_TIME COLOR PHONE`` a line (end times in
  seconds).
- ``"labels"``: HTK or MOCHA labels, ``START END PHONE`` a line, in seconds,
  or in HTK's 100 ns units (detected: every time a whole number, the last
  end at least 10000).
- ``"mbrola"``: MBROLA ``.pho``, ``PHONE DURATION_MS [POS% PITCH]...``;
  ``;`` starts a comment.
- ``"tsv"``: ``PHONE<TAB>DURATION_MS`` a line (a first line whose duration
  is not a number is a header; ``#`` comment lines).
- ``"textgrid"``: Praat TextGrid, long or short text form (UTF-8 or UTF-16);
  the phone tier (``tier=`` a name or 1-based number; by default the interval
  tier whose name contains "phone", or the only one).

Every reader returns a list of :class:`Phoneme`. Times are resolved to 100 ns
(HTK's unit, like the emolip command-line program), so that every format
describing one segmentation gives the same durations. A silence that a reader
adds itself (a gap between labels, an empty TextGrid interval) has the empty
symbol ``""``; a Session pushes the language's own pause symbol for it.
Malformed input raises :class:`emolip.EmolipError` (status ERR_PARSE) with
``"file:line: message"``.
"""

import os
import re
from fractions import Fraction
from typing import List, NamedTuple, Optional

__all__ = ["Phoneme", "read", "parse", "guess_format", "FORMATS", "parse_festival",
           "parse_labels", "parse_mbrola", "parse_tsv", "parse_textgrid", "as_phonemes"]

TICKS = 10_000_000  # 100 ns per second
FORMATS = ("festival", "labels", "mbrola", "tsv", "textgrid")
_EXTENSIONS = {".segs": "festival", ".seg": "festival", ".festival": "festival",
               ".lab": None, ".htk": "labels", ".pho": "mbrola", ".tsv": "tsv",
               ".textgrid": "textgrid"}


class Phoneme(NamedTuple):
    """A phoneme to push: symbol ('' for a silence), duration in seconds,
    stress (None: as the language table says)."""
    symbol: str
    duration: float
    stress: Optional[bool] = None


def _error(source, line, message):
    from ._support import EmolipError, Status
    return EmolipError(Status.ERR_PARSE, "%s:%s: %s" % (source, line, message))


_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def _ticks(text, scale, source, line, what):
    """A decimal number of seconds (scale 1), milliseconds (scale 1000) or
    100 ns ticks (scale TICKS) -> a whole number of ticks, exactly rounded."""
    if not _NUMBER.match(text):
        raise _error(source, line, "%s: expected a number, found %r" % (what, text))
    value = Fraction(text) * TICKS / scale
    if value < 0:
        raise _error(source, line, "%s: negative time %s" % (what, text))
    return round(value)


def _seconds(ticks):
    return ticks / TICKS


def _lines(text):
    if text.startswith("\ufeff"):
        text = text[1:]
    return text.replace("\r\n", "\n").replace("\r", "\n").split("\n")


def as_phonemes(items):
    """Phonemes, (symbol, duration) or (symbol, duration, stress) -> a list of Phoneme."""
    out = []
    for i, item in enumerate(items):
        if isinstance(item, Phoneme):
            out.append(item)
            continue
        if isinstance(item, (str, bytes)) or len(item) not in (2, 3):
            raise TypeError("phoneme %d: expected (symbol, duration[, stress]), got %r"
                            % (i, item))
        out.append(Phoneme(*item))
    return out


def parse_festival(text, source="<text>"):
    """Festival segments: ``END COLOR PHONE`` lines after a ``#`` header line."""
    lines = _lines(text)
    start = 0
    for i, line in enumerate(lines):
        if line.strip() == "#":
            start = i + 1
            break
    out, prev = [], 0
    for n, line in enumerate(lines[start:], start + 1):
        fields = line.split()
        if not fields:
            continue
        if len(fields) < 3:
            raise _error(source, n, "expected END_TIME COLOR PHONE, found %r" % line.strip())
        end = _ticks(fields[0], 1, source, n, "end time")
        if end < prev:
            raise _error(source, n, "end time %s is before the previous one" % fields[0])
        out.append(Phoneme(fields[2], _seconds(end - prev)))
        prev = end
    return out


def parse_labels(text, source="<text>"):
    """HTK / MOCHA labels: ``START END PHONE`` lines, seconds or 100 ns units.
    A gap between two labels becomes a silence (symbol '')."""
    rows = []
    for n, line in enumerate(_lines(text), 1):
        fields = line.split()
        if not fields or fields[0] in (".", "#!MLF!#") or fields[0].startswith('"'):
            continue  # blank, or MLF framing
        if len(fields) < 3:
            raise _error(source, n, "expected START END PHONE, found %r" % line.strip())
        rows.append((n, fields[0], fields[1], fields[2]))
    whole = all(re.match(r"^\d+$", r[1]) and re.match(r"^\d+$", r[2]) for r in rows)
    htk = whole and bool(rows) and int(rows[-1][2]) >= 10000
    scale = TICKS if htk else 1  # HTK: the numbers are ticks already
    out, prev = [], None
    for n, a, b, sym in rows:
        s = _ticks(a, scale, source, n, "start time")
        e = _ticks(b, scale, source, n, "end time")
        if e < s:
            raise _error(source, n, "end time %s is before the start %s" % (b, a))
        if prev is None:
            prev = 0
        if s < prev:
            raise _error(source, n, "label starts at %s, before the previous one ends" % a)
        if s > prev:
            out.append(Phoneme("", _seconds(s - prev)))
        out.append(Phoneme(sym, _seconds(e - s)))
        prev = e
    return out


def parse_mbrola(text, source="<text>"):
    """MBROLA .pho: ``PHONE DURATION_MS [POS% PITCH]...``; ``;`` comments."""
    out = []
    for n, line in enumerate(_lines(text), 1):
        fields = line.split(";", 1)[0].split()
        if not fields:
            continue
        if len(fields) < 2:
            raise _error(source, n, "expected PHONE DURATION_MS, found %r" % line.strip())
        if len(fields) % 2:
            raise _error(source, n, "pitch points come in pairs (POSITION% PITCH)")
        out.append(Phoneme(fields[0], _seconds(_ticks(fields[1], 1000, source, n, "duration"))))
    return out


def parse_tsv(text, source="<text>"):
    """TSV: ``PHONE<TAB>DURATION_MS`` lines, with an optional header line;
    ``#`` starts a comment line, except for the pause phoneme ``#<TAB>300``."""
    out, first = [], True
    for n, line in enumerate(_lines(text), 1):
        fields = line.split()
        if not fields:
            continue
        if fields[0].startswith("#") and not (len(fields) == 2 and fields[0] == "#"
                                              and _NUMBER.match(fields[1])):
            continue
        if len(fields) != 2:
            raise _error(source, n, "expected PHONE<TAB>DURATION_MS, found %d fields"
                         % len(fields))
        header, first = first and not _NUMBER.match(fields[1]), False
        if header:
            continue
        out.append(Phoneme(fields[0], _seconds(_ticks(fields[1], 1000, source, n, "duration"))))
    return out


_TG_TOKEN = re.compile(r'"((?:[^"]|"")*)"|(<exists>|<absent>)|([-+]?(?:\d+\.?\d*|\.\d+)'
                       r'(?:[eE][-+]?\d+)?)|(\[[^\]\n]*\]:?)|(![^\n]*)|([A-Za-z_][\w ]*?\s*=)'
                       r'|([A-Za-z_]\w*[?:]?)|(\s+)|(.)')


def _textgrid_tokens(text):
    """The values of a TextGrid in order (strings, numbers, flags), with their
    line numbers: the long form's 'key =' labels and '[n]:' are dropped, which
    makes it read like the short form."""
    line = 1
    for m in _TG_TOKEN.finditer(text):
        s, flag, num, _bracket, _comment, _key, word, space, other = m.groups()
        if s is not None:
            yield ("str", s.replace('""', '"'), line)
        elif flag is not None:
            yield ("flag", flag, line)
        elif num is not None:
            yield ("num", num, line)
        elif other is not None:
            yield ("bad", other, line)
        elif word is not None and word.rstrip(":?") not in ("item", "intervals", "points",
                                                            "tiers"):
            yield ("bad", word, line)
        line += m.group(0).count("\n")


def parse_textgrid(text, tier=None, source="<text>"):
    """Praat TextGrid (long or short text form): the intervals of one tier.
    Empty intervals are silences (symbol '')."""
    toks = list(_textgrid_tokens(text.lstrip("\ufeff")))
    pos = [0]

    def take(kind, what):
        if pos[0] >= len(toks):
            raise _error(source, toks[-1][2] if toks else 1, "unexpected end: expected %s" % what)
        t = toks[pos[0]]
        pos[0] += 1
        if t[0] != kind:
            raise _error(source, t[2], "expected %s, found %r" % (what, t[1]))
        return t

    if take("str", "the file type")[1] != "ooTextFile":
        raise _error(source, 1, "not a Praat text file (no File type = \"ooTextFile\")")
    if take("str", "the object class")[1] != "TextGrid":
        raise _error(source, 1, "not a TextGrid")
    take("num", "xmin")
    take("num", "xmax")
    if pos[0] < len(toks) and toks[pos[0]][0] == "flag":
        if toks[pos[0]][1] == "<absent>":
            return []
        pos[0] += 1
    ntiers = int(take("num", "the number of tiers")[1])
    tiers = []
    for _ in range(ntiers):
        cls = take("str", "a tier class")
        name = take("str", "a tier name")[1]
        take("num", "tier xmin")
        take("num", "tier xmax")
        count = int(take("num", "the number of intervals")[1])
        items = []
        if cls[1] == "IntervalTier":
            for _ in range(count):
                a = take("num", "interval xmin")
                b = take("num", "interval xmax")
                label = take("str", "interval text")
                items.append((a, b, label))
        elif cls[1] == "TextTier":
            for _ in range(count):
                take("num", "point time")
                take("str", "point mark")
        else:
            raise _error(source, cls[2], "unknown tier class %r" % cls[1])
        tiers.append((cls[1], name, cls[2], items))
    intervals = [t for t in tiers if t[0] == "IntervalTier"]
    chosen = None
    if tier is not None:
        if isinstance(tier, int):
            if not 1 <= tier <= len(tiers):
                raise _error(source, 1, "no tier %d (the file has %d)" % (tier, len(tiers)))
            chosen = tiers[tier - 1]
        else:
            named = [t for t in tiers if t[1] == tier]
            if not named:
                raise _error(source, 1, "no tier named %r (tiers: %s)"
                             % (tier, ", ".join(repr(t[1]) for t in tiers)))
            chosen = named[0]
        if chosen[0] != "IntervalTier":
            raise _error(source, chosen[2], "tier %r is a point tier, not intervals" % chosen[1])
    else:
        phones = [t for t in intervals if "phone" in t[1].lower()]
        if phones:
            chosen = phones[0]
        elif len(intervals) == 1:
            chosen = intervals[0]
        else:
            raise _error(source, 1, "which tier holds the phonemes? give tier= one of %s"
                         % ", ".join(repr(t[1]) for t in intervals) if intervals
                         else "no interval tier")
    out, prev = [], None
    for a, b, label in chosen[3]:
        s = _ticks(a[1], 1, source, a[2], "interval xmin")
        e = _ticks(b[1], 1, source, b[2], "interval xmax")
        if e < s:
            raise _error(source, b[2], "interval ends before it starts")
        if prev is not None and s != prev:
            raise _error(source, a[2], "interval starts at %s, not where the previous one ends"
                         % a[1])
        if prev is None and s > 0:
            out.append(Phoneme("", _seconds(s)))
        out.append(Phoneme(label[1].strip(), _seconds(e - s)))
        prev = e
    return out


_PARSERS = {"festival": parse_festival, "labels": parse_labels, "mbrola": parse_mbrola,
            "tsv": parse_tsv}


def guess_format(path=None, text=None):
    """The format of a file from its extension, else from its text."""
    if path is not None:
        ext = os.path.splitext(os.fspath(path))[1].lower()
        fmt = _EXTENSIONS.get(ext)
        if fmt is not None:
            return fmt
    if text is None:
        raise ValueError("give the text to guess a format from")
    body = text.lstrip("\ufeff").lstrip()
    if body.startswith("File type") or body.startswith('"ooTextFile"'):
        return "textgrid"
    lines = [l for l in _lines(text) if l.strip()]
    if any(l.strip() == "#" for l in lines):
        return "festival"
    data = [l.split(";", 1)[0].split() for l in lines if l.split(";", 1)[0].strip()]
    if data and all("\t" in l for l in lines[1:] or lines):
        return "tsv"
    if data and all(len(f) >= 2 and not _NUMBER.match(f[0]) and _NUMBER.match(f[1])
                    for f in data):
        return "mbrola"
    if data and all(len(f) >= 3 and _NUMBER.match(f[0]) and _NUMBER.match(f[1]) for f in data):
        contiguous = all(Fraction(f[1]) >= Fraction(f[0]) for f in data)
        return "labels" if contiguous else "festival"
    return "festival"


def parse(text, format=None, *, tier=None, source="<text>"):
    """Phonemes from text in a format (None: guessed from the text)."""
    fmt = format or guess_format(None, text)
    if fmt == "textgrid":
        return parse_textgrid(text, tier=tier, source=source)
    try:
        parser = _PARSERS[fmt]
    except KeyError:
        raise ValueError("unknown phoneme file format %r (one of %s)"
                         % (fmt, ", ".join(FORMATS))) from None
    return parser(text, source=source)


def _decode(data):
    if data.startswith(b"\xff\xfe") or data.startswith(b"\xfe\xff"):
        return data.decode("utf-16")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")  # Festival's Italian voices write Latin-1


def read(path, format=None, *, tier=None) -> List[Phoneme]:
    """Phonemes from a file; the format from format=, else the extension,
    else the contents."""
    with open(path, "rb") as f:
        text = _decode(f.read())
    fmt = format or guess_format(path, text)
    return parse(text, fmt, tier=tier, source=os.path.basename(os.fspath(path)))
