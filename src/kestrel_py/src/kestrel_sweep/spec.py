"""The sweep spec: a YAML file, validated field by field (each error names the field)."""
import dataclasses
import math
import os

import yaml

KEYS = ('scenario', 'design', 'samples', 'seed', 'axes', 'overrides', 'metrics', 'heatmap', 'diverged_above_m')


class SpecError(ValueError):
    pass


@dataclasses.dataclass
class Axis:
    path: str              # dotted path into the scenario file ("scenario.truth.mass")
    values: list = None    # grid: the values; random: None
    low: float = None      # random design: uniform in [low, high]
    high: float = None


@dataclasses.dataclass
class Spec:
    path: str
    scenario: str              # the scenario file (absolute)
    scenario_doc: dict         # its content, the base of every flight
    design: str                # grid | random
    axes: list
    samples: int = 0           # random design
    seed: int = 0              # random design
    overrides: dict = None     # fixed dotted-path values for every flight
    metrics: list = None       # dotted paths into kestrel_batch's metrics
    heatmap: dict = None       # {x, y, value}
    diverged_above_m: float = 5.0


def _fail(where, message):
    raise SpecError('%s: %s' % (where, message))


def _number(where, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        _fail(where, 'must be a finite number (got %r)' % (v,))
    return v


def _path_exists(doc, path):
    node = doc
    for key in path.split('.')[:-1]:
        if not isinstance(node, dict):
            return False
        node = node.get(key, {})
    return isinstance(node, dict)


def load_spec(path, config_dir):
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise SpecError('%s: cannot read: %s' % (path, e.strerror))
    except yaml.YAMLError as e:
        raise SpecError('%s: not YAML: %s' % (path, e))
    if not isinstance(doc, dict) or not isinstance(doc.get('sweep'), dict):
        _fail(path, "must be a map with a 'sweep' section")
    s = doc['sweep']
    where = lambda k: '%s: sweep.%s' % (path, k)
    for k in s:
        if k not in KEYS:
            _fail(where(k), 'unknown key (known: %s)' % ', '.join(KEYS))
    if 'scenario' not in s or not isinstance(s['scenario'], str):
        _fail(where('scenario'), 'required: a scenario file (relative to config/ or absolute)')
    scenario = s['scenario'] if os.path.isabs(s['scenario']) else os.path.join(config_dir, s['scenario'])
    try:
        with open(scenario) as f:
            scenario_doc = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        _fail(where('scenario'), 'cannot read %s: %s' % (scenario, e))
    design = s.get('design', 'grid')
    if design not in ('grid', 'random'):
        _fail(where('design'), "must be grid or random (got %r)" % (design,))
    axes_doc = s.get('axes')
    if not isinstance(axes_doc, dict) or not axes_doc:
        _fail(where('axes'), 'required: a map of dotted path -> values (grid) or [low, high] (random)')
    axes = []
    for p, v in axes_doc.items():
        w = where('axes.' + str(p))
        if not isinstance(p, str) or not p.startswith(('scenario.', 'mission.')):
            _fail(w, "must be a dotted path into the scenario file, starting 'scenario.' or 'mission.'")
        if not _path_exists(scenario_doc, p):
            _fail(w, 'does not lead into a map of the scenario file')
        if design == 'grid':
            if not isinstance(v, list) or not v:
                _fail(w, 'grid: must be a non-empty list of values')
            axes.append(Axis(p, values=list(v)))
        else:
            if not (isinstance(v, list) and len(v) == 2):
                _fail(w, 'random: must be [low, high]')
            lo, hi = _number(w + '[0]', v[0]), _number(w + '[1]', v[1])
            if not lo <= hi:
                _fail(w, 'low must be <= high (got %r, %r)' % (lo, hi))
            axes.append(Axis(p, low=lo, high=hi))
    samples, seed = 0, int(s.get('seed', 0))
    if design == 'random':
        samples = s.get('samples')
        if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= 1000000:
            _fail(where('samples'), 'random: must be an integer in [1, 1000000] (got %r)' % (samples,))
    overrides = s.get('overrides', {}) or {}
    if not isinstance(overrides, dict):
        _fail(where('overrides'), 'must be a map of dotted path -> value')
    for p in overrides:
        if not _path_exists(scenario_doc, p):
            _fail(where('overrides.' + str(p)), 'does not lead into a map of the scenario file')
    metrics = s.get('metrics', ['position_rmse_m', 'position_max_error_m', 'trajectory.rmse_m', 'mission'])
    if not isinstance(metrics, list) or not all(isinstance(m, str) for m in metrics):
        _fail(where('metrics'), 'must be a list of metric names (kestrel_batch --metrics keys, dotted)')
    heatmap = s.get('heatmap')
    if heatmap is not None:
        if not isinstance(heatmap, dict) or set(heatmap) != {'x', 'y', 'value'}:
            _fail(where('heatmap'), 'must be {x: AXIS, y: AXIS, value: METRIC}')
        names = [a.path for a in axes]
        for k in ('x', 'y'):
            if heatmap[k] not in names:
                _fail(where('heatmap.' + k), 'must be one of the axes (%s)' % ', '.join(names))
        if heatmap['value'] not in metrics:
            _fail(where('heatmap.value'), 'must be one of the metrics (%s)' % ', '.join(metrics))
    diverged = _number(where('diverged_above_m'), s.get('diverged_above_m', 5.0))
    return Spec(path=path, scenario=scenario, scenario_doc=scenario_doc, design=design, axes=axes, samples=samples,
                seed=seed, overrides=overrides, metrics=metrics, heatmap=heatmap, diverged_above_m=diverged)
