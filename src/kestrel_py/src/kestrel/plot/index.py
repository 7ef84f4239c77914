"""Draws every plot of the table the input supports into a folder and writes
its index page (index.md, and the same as index.html): each plot with its
caption, the plots skipped and why, and where the data came from."""
import html
import os

from .figures import PLOTS, SIGNAL_SOURCES, save_png


class Made:
    """One row of the index: a plot drawn (file, axes) or skipped (reason)."""

    def __init__(self, spec, file=None, axes=0, skipped=None, without=()):
        self.spec = spec
        self.file = file
        self.axes = axes
        self.skipped = skipped
        self.without = list(without)


def _reason(missing):
    """'no A, B or C in this input (from where each comes)'; an entry 'B or C' is any one of them."""
    names = [n for m in missing for n in m.split(' or ')]
    return 'no %s in this input (from %s)' % (', '.join(missing), '; '.join(SIGNAL_SOURCES.get(n, n) for n in names))


def make_plots(data, out_dir, only=None):
    """Draws the plots of PLOTS (or of the names in `only`) that `data` supports
    into out_dir/NAME.png and writes out_dir/index.md and index.html.
    Returns the list of Made rows, drawn and skipped, in table order."""
    os.makedirs(out_dir, exist_ok=True)
    made = []
    for spec in PLOTS:
        if only is not None and spec.name not in only:
            continue
        missing = spec.missing(data)
        if missing:
            made.append(Made(spec, skipped=_reason(missing)))
            continue
        fig, axes = spec.draw(data)
        path = os.path.join(out_dir, spec.name + '.png')
        n = save_png(fig, axes, path, spec.name)
        made.append(Made(spec, file=os.path.basename(path), axes=n,
                         without=[o for o in spec.optional if not data.has(o)]))
    write_markdown(data, made, os.path.join(out_dir, 'index.md'))
    write_html(data, made, os.path.join(out_dir, 'index.html'))
    return made


def _sources(data, spec):
    used = [s for s in spec.required + spec.any_of + spec.optional if s in data.signals]
    return sorted({data.signals[s].source for s in used} | (set(data.timing_sources) if 'timing' in spec.required else set()))


def write_markdown(data, made, path):
    lines = ['# Flight plots', '', 'Made by `scripts/plot` (docs/plotting.md).', '', '## Input', '',
             '| what | value |', '|---|---|']
    lines += ['| %s | %s |' % (k, str(v).replace('|', '\\|')) for k, v in data.provenance]
    lines += ['', 'Files read:', '']
    lines += ['- `%s`: %s' % (f, what) for f, what in data.files]
    if data.notes:
        lines += ['', 'Notes:', ''] + ['- %s' % n for n in data.notes]
    lines += ['', '## Plots', '']
    for m in made:
        if m.file:
            extra = ' Not in this input: %s.' % ', '.join(m.without) if m.without else ''
            lines += ['### %s' % m.spec.name, '', '%s%s (from %s)' % (m.spec.caption, extra, ', '.join(_sources(data, m.spec))),
                      '', '![%s](%s)' % (m.spec.name, m.file), '']
    skipped = [m for m in made if m.skipped]
    if skipped:
        lines += ['## Skipped', '']
        lines += ['- **%s**: %s' % (m.spec.name, m.skipped) for m in skipped]
        lines.append('')
    with open(path, 'w') as f:
        f.write('\n'.join(lines))


def write_html(data, made, path):
    e = html.escape
    out = ['<!DOCTYPE html>', '<html><head><meta charset="utf-8"><title>Flight plots</title></head><body>',
           '<h1>Flight plots</h1>', '<h2>Input</h2>', '<table>']
    out += ['<tr><td>%s</td><td>%s</td></tr>' % (e(k), e(str(v))) for k, v in data.provenance]
    out += ['</table>', '<p>Files read:</p>', '<ul>'] + ['<li><code>%s</code>: %s</li>' % (e(f), e(w)) for f, w in data.files]
    out.append('</ul>')
    if data.notes:
        out += ['<p>Notes:</p>', '<ul>'] + ['<li>%s</li>' % e(n) for n in data.notes] + ['</ul>']
    out.append('<h2>Plots</h2>')
    for m in made:
        if m.file:
            extra = ' Not in this input: %s.' % ', '.join(m.without) if m.without else ''
            out += ['<h3>%s</h3>' % e(m.spec.name), '<p>%s%s</p>' % (e(m.spec.caption), e(extra)),
                    '<img src="%s" alt="%s">' % (e(m.file), e(m.spec.name))]
    skipped = [m for m in made if m.skipped]
    if skipped:
        out += ['<h2>Skipped</h2>', '<ul>'] + ['<li><b>%s</b>: %s</li>' % (e(m.spec.name), e(m.skipped)) for m in skipped]
        out.append('</ul>')
    out.append('</body></html>')
    with open(path, 'w') as f:
        f.write('\n'.join(out) + '\n')
