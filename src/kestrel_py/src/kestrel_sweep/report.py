"""The sweep's table (CSV, and Parquet where pyarrow is installed) and its heat map."""
import csv
import math
import os

import numpy as np


def columns(spec):
    return (['id'] + [a.path for a in spec.axes] + ['status', 'reason'] + list(spec.metrics) + ['sim_s', 'wall_s', 'worker_pid'])


def write_table(spec, rows, out_dir):
    cols = columns(spec)
    path = os.path.join(out_dir, 'table.csv')
    with open(path, 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=cols, extrasaction='ignore')
        w.writeheader()
        for r in rows:
            w.writerow({k: ('' if r.get(k) is None else r.get(k)) for k in cols})
    written = [path]
    try:
        import pandas
        import pyarrow  # noqa: F401  (pandas writes Parquet through it)
    except ImportError:
        return written
    pandas.DataFrame([{k: r.get(k) for k in cols} for r in rows], columns=cols).to_parquet(
        os.path.join(out_dir, 'table.parquet'))
    written.append(os.path.join(out_dir, 'table.parquet'))
    return written


def _finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def heatmap(spec, rows, out_dir):
    """The heat map's value over its two axes, the mean over everything else swept
    (seeds, other axes) of the flights that flew; a cell with any flight that
    failed, diverged or was refused is hatched and counted in its label."""
    if not spec.heatmap:
        return None
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    hx, hy, hv = spec.heatmap['x'], spec.heatmap['y'], spec.heatmap['value']
    xs = sorted({r[hx] for r in rows})
    ys = sorted({r[hy] for r in rows})
    total = np.zeros((len(ys), len(xs)))
    count = np.zeros((len(ys), len(xs)))
    bad = np.zeros((len(ys), len(xs)), dtype=int)
    for r in rows:
        i, j = ys.index(r[hy]), xs.index(r[hx])
        if r.get('status') == 'ok' and _finite(r.get(hv)):
            total[i, j] += r[hv]
            count[i, j] += 1
        elif r.get('status') != 'ok':
            bad[i, j] += 1
    mean = np.where(count > 0, total / np.maximum(count, 1), np.nan)
    fig, ax = plt.subplots(figsize=(1.0 + 0.6 * len(xs), 1.0 + 0.5 * len(ys)), constrained_layout=True)
    im = ax.imshow(mean, origin='lower', aspect='auto', cmap='viridis')
    ax.set_xticks(range(len(xs)), ['%g' % x for x in xs], rotation=45)
    ax.set_yticks(range(len(ys)), ['%g' % y for y in ys])
    ax.set_xlabel(hx)
    ax.set_ylabel(hy)
    ax.set_title('%s (mean of the flights that flew)' % hv)
    fig.colorbar(im, ax=ax, label=hv)
    for i in range(len(ys)):
        for j in range(len(xs)):
            if bad[i, j]:
                ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch='xx', edgecolor='red', lw=0))
                ax.text(j, i, '%d bad' % bad[i, j], ha='center', va='center', color='red', fontsize=7)
    path = os.path.join(out_dir, 'heatmap.png')
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
