"""A tiny SVG line/scatter plotter for the DEM benches (standard library only): one panel,
linear axes, series of (x, y, yerr) points with a label each."""
import math

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def _ticks(lo, hi, n=5):
    if hi <= lo:
        hi = lo + 1
    step = 10 ** math.floor(math.log10((hi - lo) / n))
    for m in (1, 2, 5, 10):
        if (hi - lo) / (m * step) <= n:
            step *= m
            break
    t = math.ceil(lo / step) * step
    out = []
    while t <= hi + 1e-12 * step:
        out.append(round(t, 12))
        t += step
    return out


def panel(series, title, xlabel, ylabel, ox=0, oy=0, w=460, h=320, pad=60):
    """SVG text of one panel at (ox, oy): series = [(label, [(x, y, yerr or 0), ...]), ...]."""
    pts = [p for _, s in series for p in s]
    if not pts:
        return ""
    xs = [p[0] for p in pts]
    ys = [p[1] - p[2] for p in pts] + [p[1] + p[2] for p in pts]
    x0, x1 = min(xs), max(xs)
    y0, y1 = min(0.0, min(ys)), max(ys) * 1.08
    if x1 == x0:
        x0, x1 = x0 - 1, x1 + 1

    def X(v):
        return ox + pad + (v - x0) / (x1 - x0) * (w - 1.5 * pad)

    def Y(v):
        return oy + h - pad + (v - y0) / (y1 - y0) * -(h - 1.6 * pad)

    out = [f'<text x="{ox + w / 2}" y="{oy + 18}" text-anchor="middle" font-size="13">{title}</text>',
           f'<rect x="{X(x0)}" y="{Y(y1)}" width="{X(x1) - X(x0)}" height="{Y(y0) - Y(y1)}" '
           f'fill="none" stroke="#444"/>']
    for t in _ticks(x0, x1):
        out.append(f'<text x="{X(t)}" y="{Y(y0) + 16}" text-anchor="middle" font-size="10">{t:g}</text>')
    for t in _ticks(y0, y1):
        out.append(f'<line x1="{X(x0)}" x2="{X(x1)}" y1="{Y(t)}" y2="{Y(t)}" stroke="#ddd"/>')
        out.append(f'<text x="{X(x0) - 6}" y="{Y(t) + 4}" text-anchor="end" font-size="10">{t:g}</text>')
    out.append(f'<text x="{ox + w / 2}" y="{oy + h - 18}" text-anchor="middle" font-size="11">{xlabel}</text>')
    out.append(f'<text x="{ox + 14}" y="{oy + h / 2}" font-size="11" transform="rotate(-90 {ox + 14} '
               f'{oy + h / 2})" text-anchor="middle">{ylabel}</text>')
    for k, (label, s) in enumerate(series):
        c = COLOURS[k % len(COLOURS)]
        s = sorted(s)
        if len(s) > 1:
            d = " ".join(f"{'M' if i == 0 else 'L'}{X(p[0]):.1f},{Y(p[1]):.1f}" for i, p in enumerate(s))
            out.append(f'<path d="{d}" fill="none" stroke="{c}"/>')
        for p in s:
            out.append(f'<circle cx="{X(p[0]):.1f}" cy="{Y(p[1]):.1f}" r="3" fill="{c}"/>')
            if p[2]:
                out.append(f'<line x1="{X(p[0]):.1f}" x2="{X(p[0]):.1f}" y1="{Y(p[1] - p[2]):.1f}" '
                           f'y2="{Y(p[1] + p[2]):.1f}" stroke="{c}"/>')
        out.append(f'<text x="{X(x0) + 8}" y="{Y(y1) + 14 + 13 * k}" font-size="10" fill="{c}">{label}</text>')
    return "\n".join(out)


def write(path, panels, w=460, h=320):
    """panels: list of panel() keyword dicts, laid out in one row."""
    body = [panel(ox=i * w, w=w, h=h, **p) for i, p in enumerate(panels)]
    with open(path, "w") as f:
        f.write(f'<svg xmlns="http://www.w3.org/2000/svg" width="{w * len(panels)}" height="{h}" '
                f'font-family="sans-serif">\n<rect width="100%" height="100%" fill="white"/>\n')
        f.write("\n".join(body))
        f.write("\n</svg>\n")
