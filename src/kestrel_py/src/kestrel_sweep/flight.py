"""One flight of a sweep, as a Dask task: the scenario with the flight's values set,
flown to its end by kestrel_sim (the batch runner's flight), summarised as a row.
Whatever happens (a refused value, a diverging or failed flight) is the row's
status and reason; nothing but a worker's death escapes."""
import copy
import math
import os
import time


def set_path(doc, path, value):
    node = doc
    keys = path.split('.')
    for key in keys[:-1]:
        node = node.setdefault(key, {})
    node[keys[-1]] = value


def get_path(doc, path):
    node = doc
    for key in path.split('.'):
        if not isinstance(node, dict) or key not in node:
            return None
        node = node[key]
    return node


def _finite_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def run_flight(flight_id, inputs, base_doc, scenario_path, overrides, metrics, diverged_above_m):
    import kestrel_sim as ks  # in the worker
    row = {'id': flight_id}
    row.update(inputs)
    doc = copy.deepcopy(base_doc)
    for path, value in list(overrides.items()) + list(inputs.items()):
        set_path(doc, path, value)
    started = time.perf_counter()
    try:
        chain = ks.Chain(ks.Scenario.from_dict(doc, scenario_path))
    except ValueError as e:
        row.update(status='refused', reason=str(e), wall_s=time.perf_counter() - started)
        return row
    chain.run()
    m = chain.metrics()
    row['wall_s'] = time.perf_counter() - started
    row['sim_s'] = m.get('sim_time_s')
    for name in metrics:
        row[name] = get_path(m, name)
    row['worker_pid'] = os.getpid()
    worst = m.get('position_max_error_m')
    mission = str(m.get('mission', 'none'))
    if not _finite_number(worst) or worst > diverged_above_m:
        row.update(status='diverged', reason='largest position error %s m (limit %g m)' % (worst, diverged_above_m))
    elif mission.startswith('failed'):
        row.update(status='failed', reason=mission)
    elif not m.get('armed_time_s'):
        row.update(status='failed', reason='never armed (mission: %s)' % mission)
    else:
        row.update(status='ok', reason='')  # a mission the duration cut short is still a flight
    return row
