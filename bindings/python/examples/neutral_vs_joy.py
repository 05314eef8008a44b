#!/usr/bin/env python3
"""Neutral against joy: lip opening (ULH + LLH) on /aba/ and on "mamma".

    python3 neutral_vs_joy.py OUTPUT_DIR [--emotion joy] [--fps 100]

Runs both Italian utterances (Festival's segmentations) through the engine in
neutral and in the chosen emotion, and writes into OUTPUT_DIR:

    neutral_vs_joy.csv   utterance, time (s), lip opening in mm per emotion
    segments.csv         utterance, phoneme, start and end (s)
    neutral_vs_joy.svg   one panel per utterance, like the paper's Figure 5:
                         neutral solid, the emotion dotted, the phoneme
                         segmentation as vertical lines

The figure is plain SVG written here; nothing beyond the emolip package is
needed. (With --emotion disgust, the "mamma" panel is the paper's 5(c).)
"""

import argparse
import csv
import os
import sys
from xml.sax.saxutils import escape

try:
    import emolip
except ImportError:  # run from the source tree without installing
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    import emolip

# Festival-style segmentations: (phoneme, end time in s).
UTTERANCES = [
    ("aba", "/aba/", [("#", 0.3000), ("a1", 0.4350), ("b", 0.5130), ("a", 0.6290),
                      ("#", 1.0290)]),
    ("mamma", "mamma", [("#", 0.3000), ("m", 0.3505), ("a1", 0.4658), ("m", 0.5166),
                        ("m", 0.5645), ("a", 0.6240), ("#", 1.0240)]),
]


def durations(ends):
    out, previous = [], 0.0
    for symbol, end in ends:
        out.append((symbol, end - previous))
        previous = end
    return out


def run(emotion, fps):
    db, it = emolip.Database(), emolip.Language("it")  # loaded once, shared
    results = []
    for key, title, ends in UTTERANCES:
        curves = {}
        for emo in ("neutral", emotion):
            frames = emolip.synthesize(durations(ends), emotion=emo, db=db, lang=it, fps=fps)
            curves[emo] = (frames.times, frames.lip("opening"))
        results.append((key, title, ends, curves))
    return results


def write_csv(results, emotion, out_dir):
    with open(os.path.join(out_dir, "neutral_vs_%s.csv" % emotion), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["utterance", "time_s", "neutral_opening_mm", "%s_opening_mm" % emotion])
        for key, _title, _ends, curves in results:
            times, neutral = curves["neutral"]
            _t, other = curves[emotion]
            for t, a, b in zip(times, neutral, other):
                w.writerow([key, "%.4f" % t, "%.4f" % a, "%.4f" % b])
    with open(os.path.join(out_dir, "segments.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["utterance", "phoneme", "start_s", "end_s"])
        for key, _title, ends, _curves in results:
            start = 0.0
            for symbol, end in ends:
                w.writerow([key, symbol, "%.4f" % start, "%.4f" % end])
                start = end


def nice_step(span, target=6):
    raw = span / target
    for step in (0.05, 0.1, 0.2, 0.25, 0.5, 1, 2, 2.5, 5, 10, 20):
        if step >= raw:
            return step
    return raw


def svg_panel(x0, y0, w, h, title, ends, curves, emotion):
    """One panel: axes, the segmentation, two curves, a legend."""
    left, right, top, bottom = 56, 16, 34, 40
    pw, ph = w - left - right, h - top - bottom
    tmax = ends[-1][1]
    values = [v for _t, vs in curves.values() for v in vs]
    vmin, vmax = min(0.0, min(values)), max(values)
    step = nice_step(vmax - vmin)
    vmax = step * int(vmax / step + 0.999)
    vmin = -step * int(-vmin / step + 0.999) if vmin < 0 else 0.0

    def X(t):
        return x0 + left + pw * t / tmax

    def Y(v):
        return y0 + top + ph * (vmax - v) / (vmax - vmin)

    o = ['<g font-family="Helvetica, Arial, sans-serif" font-size="12">']
    o.append('<text x="%.1f" y="%.1f" font-size="14" font-weight="bold">%s</text>'
             % (x0 + left, y0 + 20, escape(title)))
    o.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="none" stroke="#444"/>'
             % (x0 + left, y0 + top, pw, ph))
    v = vmin
    while v <= vmax + 1e-9:
        o.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#eee"/>'
                 % (X(0), Y(v), X(tmax), Y(v)))
        o.append('<text x="%.1f" y="%.1f" text-anchor="end">%g</text>' % (X(0) - 6, Y(v) + 4, v))
        v += step
    t, tstep = 0.0, nice_step(tmax, 8)
    while t <= tmax + 1e-9:
        o.append('<text x="%.1f" y="%.1f" text-anchor="middle">%g</text>'
                 % (X(t), Y(vmin) + 16, round(t, 3)))
        t += tstep
    o.append('<text x="%.1f" y="%.1f" text-anchor="middle">time (s)</text>'
             % (X(tmax / 2), y0 + h - 6))
    o.append('<text transform="translate(%.1f %.1f) rotate(-90)" text-anchor="middle">'
             'lip opening ULH+LLH (mm)</text>' % (x0 + 16, Y((vmin + vmax) / 2)))
    start = 0.0
    for i, (symbol, end) in enumerate(ends):
        if i:
            o.append('<line class="segment" x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" '
                     'stroke="#999" stroke-width="1"/>' % (X(start), Y(vmax), X(start), Y(vmin)))
        o.append('<text x="%.1f" y="%.1f" text-anchor="middle" fill="#555">%s</text>'
                 % (X((start + end) / 2), Y(vmax) + 14, escape(symbol)))
        start = end
    styles = {"neutral": 'stroke="#1f4e9c" stroke-width="2"',
              emotion: 'stroke="#c0392b" stroke-width="2" stroke-dasharray="2 3"'}
    for name in ("neutral", emotion):
        times, vals = curves[name]
        pts = " ".join("%.1f,%.1f" % (X(t), Y(v)) for t, v in zip(times, vals))
        o.append('<polyline class="curve" data-emotion="%s" fill="none" %s points="%s"/>'
                 % (escape(name), styles[name], pts))
    lx, ly = X(tmax) - 120, Y(vmax) + 30
    for i, name in enumerate(("neutral", emotion)):
        o.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" %s/>'
                 % (lx, ly + 16 * i, lx + 28, ly + 16 * i, styles[name]))
        o.append('<text x="%.1f" y="%.1f">%s</text>' % (lx + 34, ly + 16 * i + 4, escape(name)))
    o.append("</g>")
    return o


def write_svg(results, emotion, out_dir):
    w, h = 820, 300
    o = ['<?xml version="1.0" encoding="UTF-8"?>',
         '<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d">'
         % (w, h * len(results), w, h * len(results)),
         '<rect width="100%" height="100%" fill="white"/>']
    for i, (_key, title, ends, curves) in enumerate(results):
        o.extend(svg_panel(0, i * h, w, h, "Lip opening: %s, neutral and %s" % (title, emotion),
                           ends, curves, emotion))
    o.append("</svg>")
    path = os.path.join(out_dir, "neutral_vs_%s.svg" % emotion)
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(o) + "\n")
    return path


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("output_dir")
    ap.add_argument("--emotion", default="joy", help="the emotion to compare with neutral")
    ap.add_argument("--fps", type=float, default=100, help="frames per second (default 100)")
    args = ap.parse_args(argv)
    os.makedirs(args.output_dir, exist_ok=True)
    results = run(args.emotion, args.fps)
    write_csv(results, args.emotion, args.output_dir)
    svg = write_svg(results, args.emotion, args.output_dir)
    for key, _title, _ends, curves in results:
        peak = {name: max(vals) for name, (_t, vals) in curves.items()}
        print("%-6s peak lip opening: neutral %.2f mm, %s %.2f mm"
              % (key, peak["neutral"], args.emotion, peak[args.emotion]))
    print("wrote %s" % svg)
    return 0


if __name__ == "__main__":
    sys.exit(main())
