"""scripts/sweep SPEC.yaml --out DIR [--scheduler ADDRESS] [--workers N]: see kestrel_sweep."""
import argparse
import json
import os
import platform
import shutil
import sys
import time

from .design import expand
from .flight import run_flight
from .report import heatmap, write_table
from .results import ResultsFile
from .spec import SpecError, load_spec

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), '..', '..', '..', '..'))


def parse(argv):
    p = argparse.ArgumentParser(prog='scripts/sweep', description='Many flights of one scenario over a design of its '
                                'fields, on Dask (docs/python.md, "Sweeps"); the spec format: config/sweeps/latency_mass.yaml.')
    p.add_argument('spec', help='the sweep spec (config/sweeps/*.yaml)')
    p.add_argument('--out', required=True, help='output folder; a folder with results.jsonl resumes that sweep')
    p.add_argument('--scheduler', metavar='ADDRESS', help='an existing Dask scheduler (tcp://HOST:PORT); default: a local cluster')
    p.add_argument('--workers', type=int, default=os.cpu_count() or 1,
                   help='local cluster: worker processes, one thread each (default: every core, %(default)s)')
    p.add_argument('--config', default=None, help='the config folder relative scenario paths are under (default: the workspace\'s)')
    a = p.parse_args(argv)
    if a.workers < 1:
        p.error('--workers: must be >= 1 (got %d)' % a.workers)
    return a


def progress(total):
    try:
        from tqdm import tqdm
        return tqdm(total=total, unit='flight', disable=None, file=sys.stderr)
    except ImportError:
        return None


def main(argv=None):
    a = parse(sys.argv[1:] if argv is None else argv)
    config = a.config or os.path.join(ROOT, 'config')
    try:
        spec = load_spec(a.spec, config)
    except SpecError as e:
        print('sweep: %s' % e, file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    flights = expand(spec)
    results = ResultsFile(os.path.join(a.out, 'results.jsonl'))
    todo = [f for f in flights if f.id not in results.rows]
    print('sweep: %d flights, %d already done, %d to fly' % (len(flights), len(flights) - len(todo), len(todo)), flush=True)
    shutil.copy(a.spec, os.path.join(a.out, 'spec.yaml'))
    started = time.time()
    workers = 0
    if todo:
        from distributed import Client, LocalCluster, as_completed
        if a.scheduler:
            client = Client(a.scheduler, timeout=30)
            cluster = None
        else:
            cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, host='127.0.0.1',
                                   dashboard_address=None)
            client = Client(cluster)
        try:
            client.wait_for_workers(1, timeout=60)
        except Exception:  # distributed raises its own TimeoutError type
            print('sweep: no Dask worker joined %s within 60 s' % (a.scheduler or 'the local cluster'), file=sys.stderr)
            return 1
        workers = len(client.scheduler_info()['workers'])
        # One copy of the scenario on every worker. (In a list: a scattered dict
        # becomes one piece of data per key, and the keys, 'mission' among them,
        # would then stand for those pieces in every task's arguments.)
        [base] = client.scatter([spec.scenario_doc], broadcast=True)
        by_key = {}
        futures = []
        for f in todo:
            fut = client.submit(run_flight, f.id, f.inputs, base, spec.scenario, spec.overrides, spec.metrics,
                                spec.diverged_above_m, key='flight-%s' % f.id, pure=False)
            by_key[fut.key] = f
            futures.append(fut)
        bar = progress(len(futures))
        for fut in as_completed(futures):
            f = by_key[fut.key]
            try:
                row = fut.result()
            except Exception as e:  # the task raised: a row with the reason, never the sweep's end
                row = dict(f.inputs, id=f.id, status='error', reason='%s: %s' % (type(e).__name__, e))
            results.add(row)
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
        client.close()
        if cluster is not None:
            cluster.close()
    results.close()
    elapsed = time.time() - started
    rows = [results.rows[f.id] for f in flights]
    written = write_table(spec, rows, a.out)
    hm = heatmap(spec, rows, a.out)
    statuses = {}
    for r in rows:
        statuses[r['status']] = statuses.get(r['status'], 0) + 1
    flown = [r for r in rows if r.get('wall_s') is not None and r.get('sim_s')]
    summary = {
        'spec': os.path.abspath(a.spec), 'flights': len(flights), 'flown_this_run': len(todo), 'statuses': statuses,
        'workers': workers, 'scheduler': a.scheduler or 'local', 'elapsed_s': elapsed,
        'cpu_s_per_flight': (sum(r['wall_s'] for r in flown) / len(flown)) if flown else None,
        'sim_s_per_flight': (sum(r['sim_s'] for r in flown) / len(flown)) if flown else None,
        'host': platform.node(), 'table': written, 'heatmap': hm}
    with open(os.path.join(a.out, 'summary.json'), 'w') as f:
        json.dump(summary, f, indent=2)
    print('sweep: %s; table %s%s' % (', '.join('%d %s' % (n, s) for s, n in sorted(statuses.items())),
                                     ', '.join(written), '; heat map %s' % hm if hm else ''), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
