"""scripts/plot: the command line of kestrel.plot (python3 -m kestrel.plot)."""
import argparse
import sys
import time

from .figures import PLOTS
from .index import make_plots
from .inputs import InputError, load

DESCRIPTION = 'Turns a flight into a folder of PNG plots and an index page (index.md, index.html).'
EPILOG = """INPUT is any of:
  a tick log CSV      scripts/batch SCENARIO --log FILE.csv, or the simulator's sim_log:=FILE
  a run folder        scripts/record's folder: tick log CSV, <link>.csv of the LCM links
                      (kestrel_lcm_to_csv; an lcm.log alone is converted into the --out folder
                      lcm_csv/ when the converter is built), ros.bag, manifest.json, NODE.json
  a timing folder     timing_dir:=DIR of the launch files (NODE.json per node), or one NODE.json
  one link CSV        e.g. motor_command.csv of kestrel_lcm_to_csv
Plots (a plot whose data the input lacks is skipped; the index says why):
%s
Exit status: 0 plots written, 1 the input has the data of none of the plots,
2 bad input or option (nothing written).
Examples:
  scripts/batch demo --log /tmp/demo.csv && scripts/plot /tmp/demo.csv --out /tmp/demo_plots
  roslaunch launch/demo.launch timing_dir:=/tmp/timing ... ; scripts/plot /tmp/timing --out /tmp/timing_plots
Reference: docs/plotting.md""" % '\n'.join('  %-16s %s' % (p.name, p.caption) for p in PLOTS)


def parse(argv):
    ap = argparse.ArgumentParser(prog='scripts/plot', description=DESCRIPTION, epilog=EPILOG,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('input', metavar='INPUT', help='a tick log CSV, a run folder, a timing folder or file')
    ap.add_argument('--out', metavar='DIR', required=True, help='folder for the PNGs and index.md / index.html')
    ap.add_argument('--only', metavar='NAMES', help='comma-separated plot names (default: every plot the input supports)')
    args = ap.parse_args(argv)
    if args.only is not None:
        names = [n.strip() for n in args.only.split(',') if n.strip()]
        unknown = [n for n in names if n not in [p.name for p in PLOTS]]
        if unknown or not names:
            ap.error('--only: unknown plot name(s) %s; the plots are %s'
                     % (', '.join(unknown) or '(none given)', ', '.join(p.name for p in PLOTS)))
        args.only = names
    return args


def main(argv=None):
    args = parse(sys.argv[1:] if argv is None else argv)
    start = time.monotonic()
    try:
        data = load(args.input, work_dir=args.out)
        made = make_plots(data, args.out, args.only)
    except InputError as e:
        print('plot: %s' % e, file=sys.stderr)
        return 2
    except OSError as e:
        print('plot: cannot write into --out %s: %s' % (args.out, e), file=sys.stderr)
        return 2
    drawn = [m for m in made if m.file]
    for note in data.notes:
        print('plot: note: %s' % note, file=sys.stderr)
    for m in made:
        if m.file:
            print('%-16s %s (%d axes)%s' % (m.spec.name, m.file, m.axes,
                                            ', without ' + ', '.join(m.without) if m.without else ''))
        else:
            print('%-16s skipped: %s' % (m.spec.name, m.skipped))
    print('wrote %d plots and index.md, index.html to %s in %.1f s' % (len(drawn), args.out, time.monotonic() - start))
    return 0 if drawn else 1
