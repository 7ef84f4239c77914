"""The checks of a plot PNG that kestrel.plot wrote (test_plot.py and
tests/integration/plot_recording.sh): it is not one colour, and every axes
its text metadata lists (kestrel_axes: pixel box, legend box, background)
has drawn pixels inside its box, the legend left out."""
import json

import numpy as np
from PIL import Image

DRAWN_MIN_PIXELS = 50     # a line across an axes is thousands of pixels; a blank axes has none
INSET_PX = 3              # the spines and tick marks lie on the box's edge
LEGEND_PAD_PX = 3


def png_problems(path):
    """What is wrong with one plot PNG: [] when it is not one colour and every
    axes its metadata lists has drawn pixels inside its box (outside the legend)."""
    image = Image.open(path)
    meta = image.text
    if 'kestrel_axes' not in meta or 'kestrel_axes_count' not in meta:
        return ['%s: no kestrel_axes metadata (keys %s)' % (path, sorted(meta))]
    pixels = np.asarray(image.convert('RGB')).astype(int)
    problems = []
    if (pixels == pixels[0, 0]).all():
        problems.append('%s: the whole image is one colour %s' % (path, pixels[0, 0]))
    boxes = json.loads(meta['kestrel_axes'])
    if len(boxes) != int(meta['kestrel_axes_count']):
        problems.append('%s: kestrel_axes_count %s but %d boxes' % (path, meta['kestrel_axes_count'], len(boxes)))
    for i, a in enumerate(boxes):
        x0, y0, x1, y1 = a['box']
        bg = np.array([int(a['background'][k:k + 2], 16) for k in (1, 3, 5)])
        inside = pixels[y0 + INSET_PX:y1 - INSET_PX, x0 + INSET_PX:x1 - INSET_PX]
        drawn = (np.abs(inside - bg).max(axis=2) > 30)
        if a['legend'] is not None:
            # The legend's frame is anti-aliased a pixel or two past its box.
            lx0, ly0, lx1, ly1 = a['legend']
            top, left = y0 + INSET_PX, x0 + INSET_PX
            drawn[max(ly0 - LEGEND_PAD_PX - top, 0):max(ly1 + LEGEND_PAD_PX - top, 0),
                  max(lx0 - LEGEND_PAD_PX - left, 0):max(lx1 + LEGEND_PAD_PX - left, 0)] = False
        if drawn.sum() < DRAWN_MIN_PIXELS:
            problems.append('%s: axes %d (box %s) has %d drawn pixels, expected at least %d'
                            % (path, i, a['box'], drawn.sum(), DRAWN_MIN_PIXELS))
    return problems


def axes_count(path):
    return int(Image.open(path).text['kestrel_axes_count'])
