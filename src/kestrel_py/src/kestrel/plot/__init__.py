"""kestrel.plot: a flight's logs -> a folder of PNGs and an index page.

    from kestrel.plot import load, make_plots
    data = load('out/demo.csv')              # a tick log, a run folder or a timing folder
    made = make_plots(data, 'out/plots')     # PNGs + index.md + index.html

Inputs (inputs.py), one function per plot and the table of plots with the
signals each needs (figures.py), the index page (index.py), the command
behind scripts/plot (command.py). Reference: docs/plotting.md.
"""
from .inputs import FlightData, InputError, Signal, load
from .figures import PLOTS
from .index import make_plots

__all__ = ['FlightData', 'InputError', 'PLOTS', 'Signal', 'load', 'make_plots']
