#!/usr/bin/env python3
"""MOCHA-TIMIT EMA (.ema, ASCII) to the measured-curves CSV of emolip.

Usage:
    mocha_to_csv.py [--lab FILE] [--rest auto|START,END] [--rate HZ]
                    [-o OUT.csv] FILE.ema

Writes "time,ULH,LLH,JAW,UP,LP" (seconds and millimetres, displacements from
rest) for `emolip build-db` and `emolip evaluate`. The labels need no
conversion: emolip reads MOCHA's .lab files ("START END PHONE") as they are
(pass them with --lang mocha).

The .ema file (MOCHA-TIMIT's ASCII form, 500 frames a second): one frame a
line, column 1 the time in seconds, column 2 a validity flag, then the coil
coordinates in 1/100 mm; x runs front to back (it grows toward the back of
the mouth: the tongue coils lie at larger x than the lip coils) and y runs
up. Coils used (1-based columns): lower incisor x 4, y 9; upper lip x 5,
y 10; lower lip x 6, y 11. Frames flagged 0 (invalid) are left out.

What EMA can and cannot give:
- There is no nose or skull reference for the lips in the model's sense, so
  lip opening cannot be split into the model's ULH and LLH exactly. The
  converter takes ULH = the upper lip's rise (y minus its rest) and LLH =
  the lower lip's fall (minus (y minus its rest)), both in the head-fixed
  coordinates of the recording: ULH + LLH is then exactly the change of the
  lip aperture (upper-lip y minus lower-lip y) from rest, which is what
  the evaluation compares first.
- JAW = the fall of the lower incisor coil (down positive).
- UP, LP = the forward movement of the lip coils: minus (x minus its rest),
  since x grows toward the back.
- There is no lip-width or lip-corner coil: no LW or LC column.

Rest: --rest START,END takes the mean of every coordinate over that time
interval. The default, auto, takes the labelled silence (sil) whose middle
half (from a quarter of its duration after its start to a quarter before
its end) has the smallest mean lip aperture, the lips being closest to the
model's rest ("lips lightly closed"), and the mean of every coordinate over
that middle half; without labels (--lab, by default FILE.lab beside the
.ema if it exists) or a silence holding frames, the 50 ms window of smallest
mean aperture. emolip evaluate's default rest offset (--rest auto) makes the
same choice, so its offset is then close to 0.

--rate HZ (a divisor of 500: 500, 250, 100, 50 ...) averages blocks of
frames. The first lines of the output are '#' comments saying where the
data came from, the rest chosen and the aperture range in mm.

Exit status: 0 on success, 2 on bad usage or a malformed input (with
"FILE:LINE: message" on standard error), 1 when the output cannot be
written.

The MOCHA-TIMIT data may not be used commercially and its licence must stay
with the data: convert, do not redistribute the converted files with
anything commercial. Standard library only.
"""

import argparse
import os
import sys

NATIVE_RATE = 500
# 1-based columns of the coils (MOCHA-TIMIT ASCII EMA)
COL_JAW_X, COL_JAW_Y = 4, 9
COL_UL_X, COL_UL_Y = 5, 10
COL_LL_X, COL_LL_Y = 6, 11
MIN_COLUMNS = 11
SILENCES = ("sil", "pau", "#", "sp", "h#")


class InputError(Exception):
    """A malformed input, reported as FILE:LINE: message."""


def read_ema(path):
    """Returns a list of frames (t, ulx, uly, llx, lly, jx, jy) in s and mm."""
    frames = []
    ncols = None
    try:
        f = open(path, "r", encoding="ascii", errors="strict")
    except OSError as e:
        raise InputError("%s: %s" % (path, e.strerror))
    with f:
        try:
            lines = f.read().splitlines()
        except UnicodeDecodeError:
            raise InputError("%s: not an ASCII EMA file (binary MOCHA .ema "
                             "files must be converted to ASCII first)" % path)
    for n, line in enumerate(lines, 1):
        fields = line.split()
        if not fields:
            continue
        if ncols is None:
            ncols = len(fields)
            if ncols < MIN_COLUMNS:
                raise InputError("%s:%d: %d columns, expected at least %d "
                                 "(time, flag, coil coordinates)"
                                 % (path, n, ncols, MIN_COLUMNS))
        elif len(fields) != ncols:
            raise InputError("%s:%d: %d columns, the first frame has %d"
                             % (path, n, len(fields), ncols))
        try:
            values = [float(x) for x in fields]
        except ValueError:
            raise InputError("%s:%d: a field is not a number" % (path, n))
        if any(v != v or v in (float("inf"), float("-inf")) for v in values):
            raise InputError("%s:%d: a field is not a finite number" % (path, n))
        if frames and values[0] <= frames[-1][0]:
            raise InputError("%s:%d: time %s does not increase" % (path, n, fields[0]))
        if values[1] == 0:
            continue  # invalid frame
        c = lambda col: values[col - 1] / 100.0
        frames.append((values[0], c(COL_UL_X), c(COL_UL_Y), c(COL_LL_X),
                       c(COL_LL_Y), c(COL_JAW_X), c(COL_JAW_Y)))
    if len(frames) < 2:
        raise InputError("%s: fewer than two valid frames" % path)
    return frames


def read_lab(path):
    """MOCHA labels: (start, end, phone) a line."""
    labels = []
    try:
        f = open(path, "r", encoding="utf-8")
    except OSError as e:
        raise InputError("%s: %s" % (path, e.strerror))
    with f:
        for n, line in enumerate(f.read().splitlines(), 1):
            fields = line.split()
            if not fields:
                continue
            if len(fields) < 3:
                raise InputError("%s:%d: expected START END PHONE" % (path, n))
            try:
                a, b = float(fields[0]), float(fields[1])
            except ValueError:
                raise InputError("%s:%d: expected START END PHONE" % (path, n))
            if b < a:
                raise InputError("%s:%d: ends before it starts" % (path, n))
            labels.append((a, b, fields[2]))
    return labels


def aperture(fr):
    return fr[2] - fr[4]  # upper-lip y minus lower-lip y


def mean_frames(frames):
    n = len(frames)
    return tuple(sum(fr[k] for fr in frames) / n for k in range(7))


def choose_rest(frames, labels, spec):
    """Returns (rest coordinates, description)."""
    if spec != "auto":
        a, b = spec
        inside = [fr for fr in frames if a <= fr[0] <= b]
        if not inside:
            raise InputError("--rest %g,%g: no frame in that interval" % (a, b))
        return mean_frames(inside), "mean over %.3f to %.3f s" % (a, b)
    best = None
    for start, end, phone in labels or []:
        if phone.lower() not in SILENCES:
            continue
        q = (end - start) / 4
        inside = [fr for fr in frames if start + q <= fr[0] <= end - q]
        if not inside:
            continue
        m = mean_frames(inside)
        if best is None or aperture(m) < aperture(best[0]):
            best = (m, "mean over the middle half (%.3f to %.3f s) of the "
                       "silence with the smallest lip aperture"
                    % (start + q, end - q))
    if best:
        return best
    window = max(1, int(round(0.05 * NATIVE_RATE)))
    best_i, best_ap = 0, None
    for i in range(0, len(frames) - window + 1):
        ap = sum(aperture(fr) for fr in frames[i:i + window]) / window
        if best_ap is None or ap < best_ap:
            best_i, best_ap = i, ap
    chunk = frames[best_i:best_i + window]
    return mean_frames(chunk), ("mean over the 50 ms of smallest lip aperture "
                                "(%.3f to %.3f s)" % (chunk[0][0], chunk[-1][0]))


def downsample(frames, rate):
    if rate == NATIVE_RATE:
        return frames
    k = NATIVE_RATE // rate
    out = []
    for i in range(0, len(frames) - k + 1, k):
        block = frames[i:i + k]
        m = list(mean_frames(block))
        m[0] = block[0][0] + (block[-1][0] - block[0][0]) / 2
        out.append(tuple(m))
    return out


def fixed(x):
    s = "%.4f" % x
    return "0.0000" if s == "-0.0000" else s


def convert(frames, rest):
    """Rows (t, ULH, LLH, JAW, UP, LP) in mm from rest."""
    rows = []
    for t, ulx, uly, llx, lly, jx, jy in frames:
        rows.append((t, uly - rest[2], -(lly - rest[4]), -(jy - rest[6]),
                     -(ulx - rest[1]), -(llx - rest[3])))
    return rows


def parse_rest(text):
    if text == "auto":
        return "auto"
    parts = text.split(",")
    try:
        a, b = float(parts[0]), float(parts[1])
        if len(parts) != 2 or not (0 <= a < b):
            raise ValueError
    except (ValueError, IndexError):
        raise argparse.ArgumentTypeError("'%s' is not auto or START,END "
                                         "(seconds, START < END)" % text)
    return (a, b)


def parse_rate(text):
    try:
        r = int(text)
    except ValueError:
        r = 0
    if r <= 0 or NATIVE_RATE % r != 0:
        raise argparse.ArgumentTypeError("'%s' is not a divisor of %d"
                                         % (text, NATIVE_RATE))
    return r


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog="mocha_to_csv.py",
        description="MOCHA-TIMIT ASCII EMA to emolip's measured-curves CSV "
                    "(time,ULH,LLH,JAW,UP,LP in mm from rest).")
    ap.add_argument("ema", help="the .ema file (ASCII, 500 Hz)")
    ap.add_argument("--lab", help="its labels (default: the .lab beside it, "
                                  "if any), used to find the rest")
    ap.add_argument("--rest", type=parse_rest, default="auto",
                    help="auto (default: the silence with the most closed "
                         "lips) or START,END in seconds")
    ap.add_argument("--rate", type=parse_rate, default=NATIVE_RATE,
                    help="output frames a second, a divisor of 500 (default 500)")
    ap.add_argument("-o", "--output", default="-",
                    help="output CSV (default: standard output)")
    args = ap.parse_args(argv)
    try:
        frames = read_ema(args.ema)
        lab = args.lab
        if lab is None:
            guess = os.path.splitext(args.ema)[0] + ".lab"
            lab = guess if os.path.exists(guess) else None
        labels = read_lab(lab) if lab else None
        rest, how = choose_rest(frames, labels, args.rest)
    except InputError as e:
        print("mocha_to_csv.py: %s" % e, file=sys.stderr)
        return 2
    apertures = [aperture(fr) for fr in frames]
    rows = convert(downsample(frames, args.rate), rest)
    out = []
    out.append("# emolip measured curves converted by tools/mocha_to_csv.py from %s"
               % os.path.basename(args.ema))
    out.append("# MOCHA-TIMIT (Queen Margaret University College): research, "
               "educational and individual use only; no commercial use")
    out.append("# ULH upper-lip rise, LLH lower-lip fall, JAW lower-incisor fall, "
               "UP/LP lip coils forward; mm from rest")
    out.append("# rest: %s" % how)
    out.append("# rest aperture (upper-lip y minus lower-lip y): %.3f mm; "
               "aperture range %.3f to %.3f mm"
               % (aperture(rest), min(apertures), max(apertures)))
    out.append("time,ULH,LLH,JAW,UP,LP")
    for r in rows:
        out.append("%.4f,%s" % (r[0], ",".join(fixed(x) for x in r[1:])))
    text = "\n".join(out) + "\n"
    try:
        if args.output == "-":
            sys.stdout.write(text)
            sys.stdout.flush()
        else:
            with open(args.output, "w", encoding="ascii") as f:
                f.write(text)
    except OSError as e:
        print("mocha_to_csv.py: %s: %s" % (args.output, e.strerror),
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
