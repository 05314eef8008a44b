#!/usr/bin/env python3
"""The paper's Figure 4 from the engine's own introspection: coarticulation in
the Italian word "mostra".

(a) the influence of /o/ on /s/, /t/ and /r/: the logistic function
    f(t) = a / (1 + exp(-b t)) + c (f(0) = 0, f(1) = 1) and the weight k the
    engine gave each consonant, at its distance from /o/;
(b) the upper-lip protrusion (UP) targets over /ostra/: the three points of
    each vowel, and for each consonant its targets recorded in the /oCo/ and
    /aCa/ contexts and the mixed target the engine computed, with an arrow
    from the /oCo/ target to it; the UP curve of the frames behind them.

Usage: python3 figure4_mostra.py [OUTDIR]   (writes figure4_mostra.svg and
figure4_mostra.csv; run from anywhere inside the source tree or with the
package installed).
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import emolip  # noqa: E402

# Festival's lp_diphone segmentation of "mostra" (phoneme, seconds)
MOSTRA = [("#", 0.3000), ("m", 0.0632), ("o1", 0.0982), ("s", 0.0786),
          ("t", 0.0837), ("r", 0.0369), ("a", 0.0718), ("#", 0.4000)]
STEEPNESS = 4.5   # the database's b for /o/ (rank 4) over /a/ (rank 1)


def logistic(b, t):
    a = 1.0 / (1.0 / (1.0 + math.exp(-b)) - 0.5)
    return a / (1.0 + math.exp(-b * t)) - a / 2.0


def analyse():
    db = emolip.Database()
    session = emolip.Session(db, emolip.Language("it"), info=True, fps=200)
    session.push_many(MOSTRA)
    session.finish()
    frames = list(session)
    infos = session.infos()
    vowel_o = next(p for p in infos if p.symbol == "o1")
    vowel_a = next(p for p in infos if p.symbol == "a")
    apex_o, apex_a = vowel_o.targets["UP"][1][0], vowel_a.targets["UP"][1][0]
    contexts = [v.name for v in db.visemes if v.kind == "vowel"]
    rows = []
    for p in infos:
        if p.kind != "consonant" or p.context != ("o", "a"):
            continue
        mid = p.start + p.duration / 2.0
        t = (mid - apex_o) / (apex_a - apex_o)
        time, value = p.targets["UP"][0]
        oco = db.target(p.visemes[0], "UP", slot=contexts.index("o"))[1]
        aca = db.target(p.visemes[0], "UP", slot=contexts.index("a"))[1]
        rows.append(dict(symbol=p.symbol, t=t, k=p.k["UP"], time=time,
                         target=value, rate=p.rate_factor, oCo=oco, aCa=aca))
    return frames, infos, rows


def svg(frames, infos, rows):
    w, h = 900, 380
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" '
           f'font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>']

    # (a) the influence function
    x0, y0, pw, ph = 60, 40, 320, 280
    px = lambda x: x0 + x * pw  # noqa: E731
    py = lambda y: y0 + ph - y * ph  # noqa: E731
    out.append(f'<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>')
    pts = " ".join(f"{px(i / 100):.1f},{py(logistic(STEEPNESS, i / 100)):.1f}" for i in range(101))
    out.append(f'<polyline points="{pts}" fill="none" stroke="black" stroke-width="1.5"/>')
    for r in rows:
        x, y = px(1.0 - r["t"]), py(r["k"])
        out.append(f'<circle cx="{x:.1f}" cy="{y:.1f}" r="4" fill="#c0392b"/>')
        out.append(f'<text x="{x + 6:.1f}" y="{y + 14:.1f}">/{r["symbol"]}/ k = {r["k"]:.3f}</text>')
    for v in (0, 0.5, 1):
        out.append(f'<text x="{px(v) - 8:.1f}" y="{y0 + ph + 16}">{v:g}</text>')
        out.append(f'<text x="{x0 - 28}" y="{py(v) + 4:.1f}">{v:g}</text>')
    out.append(f'<text x="{x0}" y="{y0 - 12}">(a) influence of /o/: f(1 - d), b = {STEEPNESS}</text>')
    out.append(f'<text x="{x0 + pw / 2 - 60}" y="{y0 + ph + 32}">1 - distance from /o/</text>')

    # (b) UP targets over /ostra/
    x1 = 460
    start = next(p for p in infos if p.symbol == "o1").start
    end = next(p for p in infos if p.symbol == "a")
    end = end.start + end.duration
    values = [f.lip.UP for f in frames] + [r["oCo"] for r in rows] + [r["aCa"] for r in rows]
    lo, hi = min(values + [0.0]) - 0.3, max(values) + 0.3
    qx = lambda t: x1 + (t - start) / (end - start) * pw * 1.2  # noqa: E731
    qy = lambda v: y0 + ph - (v - lo) / (hi - lo) * ph  # noqa: E731
    out.append(f'<rect x="{x1}" y="{y0}" width="{pw * 1.2:.0f}" height="{ph}" fill="none" stroke="#888"/>')
    curve = " ".join(f"{qx(f.time):.1f},{qy(f.lip.UP):.1f}" for f in frames if start <= f.time <= end)
    out.append(f'<polyline points="{curve}" fill="none" stroke="#7f8c8d" stroke-width="1"/>')
    for p in infos:
        if p.start + p.duration <= start or p.start >= end:
            continue
        out.append(f'<line x1="{qx(p.start):.1f}" y1="{y0}" x2="{qx(p.start):.1f}" '
                   f'y2="{y0 + ph}" stroke="#ddd"/>')
        out.append(f'<text x="{qx(p.start + p.duration / 2) - 6:.1f}" y="{y0 + ph + 16}">{p.symbol}</text>')
        if p.kind == "vowel":
            for t, v in p.targets["UP"]:
                out.append(f'<circle cx="{qx(t):.1f}" cy="{qy(v):.1f}" r="3.5" fill="#2c3e50"/>')
    for r in rows:
        x = qx(r["time"])
        out.append(f'<circle cx="{x:.1f}" cy="{qy(r["oCo"]):.1f}" r="3.5" fill="none" stroke="#2980b9"/>')
        out.append(f'<circle cx="{x:.1f}" cy="{qy(r["aCa"]):.1f}" r="3.5" fill="none" stroke="#e67e22"/>')
        out.append(f'<line x1="{x:.1f}" y1="{qy(r["oCo"]):.1f}" x2="{x:.1f}" y2="{qy(r["target"]):.1f}" '
                   f'stroke="#c0392b" stroke-width="1.2"/>')
        out.append(f'<circle cx="{x:.1f}" cy="{qy(r["target"]):.1f}" r="4" fill="#c0392b"/>')
    out.append(f'<text x="{x1}" y="{y0 - 12}">(b) UP targets of /ostra/ (mm): '
               f'<tspan fill="#2980b9">oCo</tspan>, <tspan fill="#e67e22">aCa</tspan>, '
               f'<tspan fill="#c0392b">mixed</tspan></text>')
    out.append(f'<text x="{x1 - 36}" y="{qy(0) + 4:.1f}">0</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    outdir = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(outdir, exist_ok=True)
    frames, infos, rows = analyse()
    ks = [r["k"] for r in rows]
    if [r["symbol"] for r in rows] != ["s", "t", "r"] or ks != sorted(ks, reverse=True):
        sys.exit("unexpected: /o/ should dominate s t r with decreasing k, got %s" % rows)
    with open(os.path.join(outdir, "figure4_mostra.csv"), "w") as f:
        f.write("symbol,t,k_UP,target_time,target_UP,rate_factor,oCo_UP,aCa_UP\n")
        for r in rows:
            f.write("{symbol},{t:.4f},{k:.4f},{time:.4f},{target:.4f},{rate:.4f},"
                    "{oCo:.4f},{aCa:.4f}\n".format(**r))
    with open(os.path.join(outdir, "figure4_mostra.svg"), "w") as f:
        f.write(svg(frames, infos, rows))
    for r in rows:
        print("/{symbol}/ t = {t:.3f}  k(UP) = {k:.3f}  UP target {target:.3f} mm "
              "(oCo {oCo:.3f}, aCa {aCa:.3f})".format(**r))
    print("wrote", os.path.join(outdir, "figure4_mostra.svg"))


if __name__ == "__main__":
    main()
