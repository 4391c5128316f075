#!/usr/bin/env python3
"""The scale benchmark's growth as an SVG (docs/screenshots/scale.svg), from the lines that
tests/bench/scale_benchmark.sh prints (a header line, then one line per library size):

    tests/bench/scale_benchmark.sh OUT 100 1000 10000 > scale.txt
    tests/bench/scale_plot.py scale.txt docs/screenshots/scale.svg

Four panels over the number of references (log scale): the open time, a fresh process's photo,
its memory, and recall. Python's standard library only (no plotting package on the machine)."""
import math
import sys

PANELS = [("open_ms", "open (ms)"), ("photo_s", "one photo, fresh process (s)"),
          ("photo_MB", "its memory (MB)"), ("recall", "recall, 100 photos")]
W, H, PAD = 300, 200, 44


def panel(rows, key, title, x0, y0):
    xs = [math.log10(float(r["refs"])) for r in rows]
    ys = [float(r[key]) for r in rows]
    lo, hi = (0.8, 1.0) if key == "recall" else (0.0, max(ys) * 1.15)
    xl, xh = min(xs) - 0.2, max(xs) + 0.2
    px = lambda x: x0 + PAD + (x - xl) / (xh - xl) * (W - PAD - 10)
    py = lambda y: y0 + H - PAD + 10 - (y - lo) / (hi - lo) * (H - PAD - 10)
    out = [f'<text x="{x0 + W / 2}" y="{y0 + 14}" text-anchor="middle" font-weight="bold">{title}</text>',
           f'<line x1="{px(xl)}" y1="{py(lo)}" x2="{px(xh)}" y2="{py(lo)}" stroke="black"/>',
           f'<line x1="{px(xl)}" y1="{py(lo)}" x2="{px(xl)}" y2="{py(hi)}" stroke="black"/>']
    for k in range(5):
        v = lo + (hi - lo) * k / 4
        out.append(f'<text x="{px(xl) - 4}" y="{py(v) + 4}" text-anchor="end">{v:.3g}</text>')
    for r, x in zip(rows, xs):
        out.append(f'<text x="{px(x)}" y="{py(lo) + 16}" text-anchor="middle">{int(float(r["refs"])):,}</text>')
    points = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in zip(xs, ys))
    out.append(f'<polyline points="{points}" fill="none" stroke="#1f77b4" stroke-width="2"/>')
    for x, y in zip(xs, ys):
        out.append(f'<circle cx="{px(x):.1f}" cy="{py(y):.1f}" r="3" fill="#1f77b4"/>')
        out.append(f'<text x="{px(x):.1f}" y="{py(y) - 7:.1f}" text-anchor="middle">{y:g}</text>')
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: scale_plot.py SCALE.txt OUT.svg")
    lines = [l.split() for l in open(sys.argv[1]) if l.strip()]
    header, rows = lines[0], [dict(zip(lines[0], l)) for l in lines[1:]]
    missing = [k for k, _ in PANELS if k not in header]
    if missing or not rows:
        sys.exit(f"{sys.argv[1]}: not scale_benchmark.sh output (missing {missing or 'rows'})")
    body = []
    for i, (key, title) in enumerate(PANELS):
        body += panel(rows, key, title, (i % 2) * W, (i // 2) * H)
    svg = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{2 * W}" height="{2 * H + 20}" font-family="sans-serif" '
           f'font-size="11"><rect width="100%" height="100%" fill="white"/>{"".join(body)}'
           f'<text x="{W}" y="{2 * H + 14}" text-anchor="middle">references in the library (log scale)</text></svg>\n')
    open(sys.argv[2], "w").write(svg)


if __name__ == "__main__":
    main()
