#!/usr/bin/env python3
"""Draws the charts of docs/PERFORMANCE.md from that file's own tables, so a chart never says
something its table does not: docs/render-methods.svg (GPU ms per frame by render pass, from
the two tables of "Four render methods compared") and docs/solver-realtime.svg (simulated
seconds per wall second, from the lavapipe table of "The two solvers" and the SwiftShader
table of "Both solvers"). usage: scripts/perf-charts.py   (from the repository root)"""
import math
import re
import sys
from pathlib import Path

DOC = Path('docs/PERFORMANCE.md')
PASS_COLOURS = {
    'scene': '#9aa5b1', 'fluid depth': '#1f4e9c', 'thickness': '#2a9d8f', 'smoothing': '#8ab17d',
    'normals': '#e9c46a', 'shade': '#e76f51', 'particles': '#6d597a', 'volume': '#b56576',
    'ray march': '#355070', 'mesh': '#f4a261',
}
SOLVER_COLOURS = {'pbf': '#1f4e9c', 'wcsph': '#d08030'}


def section(text, heading):
    """The text under the first heading that starts with `heading`, up to the next heading."""
    m = re.search(r'^#+ ' + re.escape(heading) + r'.*$', text, re.M)
    if not m:
        sys.exit(f'perf-charts: no section "{heading}" in {DOC}')
    rest = text[m.end():]
    end = re.search(r'^#+ ', rest, re.M)
    return rest[:end.start()] if end else rest


def tables(text):
    """Every Markdown table in `text`: a list of rows, each a dict from header to cell."""
    out, block = [], []
    for line in text.splitlines() + ['']:
        if line.startswith('|'):
            block.append([c.strip() for c in line.strip().strip('|').split('|')])
        elif block:
            header, rows = block[0], [r for r in block[2:]]
            out.append([dict(zip(header, r)) for r in rows])
            block = []
    return out


def number(cell):
    return float(re.sub(r'[^0-9.eE+-]', '', cell.replace(' ', '')))


def mean_of_runs(cell):
    """'0.072 / 0.102' is two runs: their mean; a bold cell loses its stars."""
    runs = [number(x) for x in cell.replace('*', '').split('/')]
    return sum(runs) / len(runs), cell.replace('*', '').strip()


def render_methods(text):
    body = section(text, 'Four render methods compared')
    found = [t for t in tables(body) if t and 'per pass' in t[0]]
    if len(found) < 2:
        sys.exit('perf-charts: the render tables are missing')
    groups = [('lavapipe', found[0]), ('SwiftShader', found[1])]
    bars = []
    for adapter, rows in groups:
        for row in rows:
            passes = []
            for part in row['per pass'].split(','):
                name, ms = part.strip().rsplit(' ', 1)
                passes.append((name, float(ms)))
            bars.append((f"{adapter} {row['canvas']}", row['method'], number(row['total']), passes))
    width, left, bar_h, gap = 760, 250, 16, 6
    longest = max(b[2] for b in bars)
    scale = (width - left - 90) / longest
    rows_y, y, last = [], 50, None
    for b in bars:
        if b[0] != last:
            y += 14
            rows_y.append(('label', b[0], y))
            last = b[0]
        rows_y.append(('bar', b, y))
        y += bar_h + gap
    height = y + 60
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12">',
           '<rect width="100%" height="100%" fill="white"/>',
           f'<text x="{width / 2}" y="18" text-anchor="middle" font-size="13">GPU ms per frame by render pass, dam break, 15 625 particles</text>',
           f'<text x="{width / 2}" y="34" text-anchor="middle" fill="#555">CPU adapters (no GPU): lavapipe natively, SwiftShader in headless Chromium; shorter is faster</text>']
    for kind, item, y in rows_y:
        if kind == 'label':
            out.append(f'<text x="10" y="{y + 10}" font-weight="bold">{item}</text>')
            continue
        _, method, total, passes = item
        out.append(f'<text x="{left - 8}" y="{y + 24}" text-anchor="end">{method}</text>')
        x = left
        for name, ms in passes:
            w = ms * scale
            out.append(f'<rect x="{x:.1f}" y="{y + 12}" width="{w:.1f}" height="{bar_h}" fill="{PASS_COLOURS.get(name, "#999")}"><title>{name} {ms} ms</title></rect>')
            x += w
        out.append(f'<text x="{x + 6:.1f}" y="{y + 24}">{total:.0f} ms</text>')
    lx, ly = 10, height - 30
    for name, colour in PASS_COLOURS.items():
        out.append(f'<rect x="{lx}" y="{ly}" width="10" height="10" fill="{colour}"/><text x="{lx + 14}" y="{ly + 9}">{name}</text>')
        lx += 18 + 7 * len(name)
    out.append('</svg>')
    return '\n'.join(out) + '\n'


def solver_realtime(text):
    lava = [t for t in tables(section(text, 'The two solvers')) if t and 'solver' in t[0]][0]
    swift = [t for t in tables(section(text, 'Both solvers')) if t and 'render' in t[0]][0]
    groups = []
    for row in lava:
        groups.append((f"lavapipe, {row['particles']}", row['solver'], *mean_of_runs(row['**realtime**'])))
    for row in swift:
        solver = row['solver'].split()[0]
        groups.append((f"SwiftShader, {row['particles']}, {row['render']}", solver, *mean_of_runs(row['**realtime**'])))
    lo, hi = 1e-4, 1.0
    width, left, right = 720, 250, 560
    x_of = lambda v: left + (math.log10(max(v, lo)) - math.log10(lo)) / (math.log10(hi) - math.log10(lo)) * (right - left)
    labels = []
    for g in groups:
        if g[0] not in labels:
            labels.append(g[0])
    height = 40 + 56 * len(labels) + 30
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12">',
           '<rect width="100%" height="100%" fill="white"/>',
           f'<text x="{width / 2}" y="18" text-anchor="middle" font-size="13">Simulated seconds per wall second (log scale; higher is better)</text>']
    for tick in (1e-3, 1e-2, 1e-1):
        x = x_of(tick)
        out.append(f'<line x1="{x:.1f}" y1="28" x2="{x:.1f}" y2="{height - 22}" stroke="#ddd"/><text x="{x:.1f}" y="{height - 8}" text-anchor="middle">{tick:g}</text>')
    for k, label in enumerate(labels):
        y0 = 36 + 56 * k
        out.append(f'<text x="{left - 8}" y="{y0 + 24}" text-anchor="end">{label}</text>')
        for j, (_, solver, value, shown) in enumerate([g for g in groups if g[0] == label]):
            y = y0 + 22 * j
            w = x_of(value) - left
            c = SOLVER_COLOURS.get(solver, '#999')
            out.append(f'<rect x="{left}" y="{y}" width="{w:.1f}" height="18" fill="{c}"/>')
            out.append(f'<text x="{left + w + 4:.1f}" y="{y + 13}" fill="{c}">{solver.upper()} {shown}</text>')
    out.append('</svg>')
    return '\n'.join(out) + '\n'


def main():
    text = DOC.read_text(encoding='utf8')
    Path('docs/render-methods.svg').write_text(render_methods(text), encoding='utf8')
    Path('docs/solver-realtime.svg').write_text(solver_realtime(text), encoding='utf8')
    print('perf-charts: wrote docs/render-methods.svg and docs/solver-realtime.svg')


if __name__ == '__main__':
    main()
