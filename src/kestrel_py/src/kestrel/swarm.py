"""Swarm: the same calls on several vehicles at once."""
import yaml

from . import convert
from .errors import InvalidArgument, KestrelError, SwarmError
from .fleet import LAUNCH_KEYS
from .vehicle import Vehicle

_VEHICLE_OPTIONS = {'pose_source', 'connect_timeout', 'wall_guard_factor', 'wall_guard_min'}


def parse_swarm_yaml(text, source='<yaml>'):
    """The vehicles of a swarm file -> {name: {Vehicle options}} (in file order). Accepted:
    a list of names; or {vehicles: [names]}; or {vehicles: {name: {pose_source: ..., ...}}}."""
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise InvalidArgument('%s: not YAML: %s' % (source, e))
    if isinstance(doc, dict):
        unknown = set(doc) - {'vehicles'}
        if unknown:
            raise InvalidArgument('%s: unknown key(s) %s (expected vehicles)' % (source, ', '.join(sorted(map(str, unknown)))))
        if 'vehicles' not in doc:
            raise InvalidArgument('%s: missing key vehicles' % source)
        doc = doc['vehicles']
    if isinstance(doc, list):
        doc = {n: None for n in doc} if all(isinstance(n, str) for n in doc) and len(set(doc)) == len(doc) else doc
    if not isinstance(doc, dict) or not doc:
        raise InvalidArgument('%s: vehicles: expected a non-empty list of distinct names or a mapping '
                              'name -> options, got %r' % (source, doc))
    out = {}
    for name, opts in doc.items():
        convert.namespace(name)
        opts = {} if opts is None else opts
        if not isinstance(opts, dict):
            raise InvalidArgument('%s: vehicles.%s: expected a mapping of options, got %r' % (source, name, opts))
        # A fleet file's launch keys (kestrel/fleet.py: type, start, ...) are the launch's, not ours.
        opts = {k: v for k, v in opts.items() if k not in LAUNCH_KEYS}
        unknown = set(opts) - _VEHICLE_OPTIONS
        if unknown:
            raise InvalidArgument('%s: vehicles.%s: unknown option(s) %s (expected %s)'
                                  % (source, name, ', '.join(sorted(map(str, unknown))), ', '.join(sorted(_VEHICLE_OPTIONS))))
        out[name.strip('/')] = dict(opts)
    return out


class Swarm:
    """Several vehicles by name: Swarm(["a", "b"]); swarm["a"] is a's Vehicle.

    Every call is sent to every vehicle first, then waited for on each (each with its
    own timeout). When any vehicle fails, SwarmError is raised once all were tried;
    its .errors maps each failing vehicle to its exception (Refused, Aborted, Timeout).
    Options (pose_source, connect_timeout, ...) go to every Vehicle.
    """

    def __init__(self, names, **options):
        if isinstance(names, dict):
            per = {n: dict(options, **(o or {})) for n, o in names.items()}
        else:
            if isinstance(names, str) or not hasattr(names, '__iter__'):
                raise InvalidArgument('Swarm: expected a list of vehicle names, got %r' % (names,))
            names = list(names)
            if not names:
                raise InvalidArgument('Swarm: expected at least one vehicle name, got none')
            per = {}
            for n in names:
                key = convert.namespace(n)[1:]
                if key in per:
                    raise InvalidArgument('Swarm: vehicle %r given twice' % (n,))
                per[key] = dict(options)
        self._vehicles = {}
        errors = {}
        for name, opts in per.items():
            try:
                self._vehicles[name] = Vehicle(name, **opts)
            except KestrelError as e:
                errors[name] = e
        if errors:
            raise SwarmError('connect', errors)

    @classmethod
    def from_yaml(cls, path, **options):
        """A Swarm of the vehicles a YAML file lists (see parse_swarm_yaml)."""
        try:
            with open(path) as fh:
                text = fh.read()
        except OSError as e:
            raise InvalidArgument('Swarm.from_yaml: cannot read %s: %s' % (path, e))
        return cls(parse_swarm_yaml(text, path), **options)

    # --- access --------------------------------------------------------------------
    def __getitem__(self, name):
        try:
            return self._vehicles[name.strip('/') if isinstance(name, str) else name]
        except KeyError:
            raise KeyError('no vehicle %r in this swarm (it has %s)' % (name, ', '.join(self._vehicles)))

    def __iter__(self):
        return iter(self._vehicles.values())

    def __len__(self):
        return len(self._vehicles)

    @property
    def names(self):
        return list(self._vehicles)

    @property
    def states(self):
        """{name: state}"""
        return {n: v.state for n, v in self._vehicles.items()}

    @property
    def poses(self):
        """{name: Pose}"""
        return {n: v.pose for n, v in self._vehicles.items()}

    @property
    def statuses(self):
        """{name: FlightStatus}"""
        return {n: v.status for n, v in self._vehicles.items()}

    # --- calls ---------------------------------------------------------------------
    def _each(self, call, start, vehicles=None, wait=True):
        """start(vehicle) sends and returns a waitable (or a value); then every waitable is
        waited for. Returns {name: result}; SwarmError when any failed."""
        names = list(self._vehicles) if vehicles is None else vehicles
        pending, errors, results = {}, {}, {}
        for n in names:
            try:
                pending[n] = start(self._vehicles[n])
            except KestrelError as e:
                errors[n] = e
        for n, p in pending.items():
            if wait and hasattr(p, 'wait'):
                try:
                    results[n] = p.wait()
                except KestrelError as e:
                    errors[n] = e
            else:
                results[n] = p
        if errors:
            raise SwarmError(call, errors)
        return results

    def _targets(self, what, values):
        if not isinstance(values, dict):
            raise InvalidArgument('%s: expected a dict vehicle name -> value, got %r' % (what, values))
        unknown = [n for n in values if n not in self._vehicles]
        if unknown:
            raise InvalidArgument('%s: no vehicle %s in this swarm (it has %s)'
                                  % (what, ', '.join(map(repr, unknown)), ', '.join(self._vehicles)))
        return values

    def arm(self, wait=True, timeout=5.0):
        return self._each('arm', lambda v: v.arm(wait=False, timeout=timeout), wait=wait)

    def disarm(self, wait=True, timeout=5.0):
        return self._each('disarm', lambda v: v.disarm(wait=False, timeout=timeout), wait=wait)

    def takeoff(self, height=1.0, duration=0.0, wait=True, timeout=None):
        """Every vehicle takes off (height: one number for all, or a dict name -> height),
        then each is waited for until flying."""
        heights = self._targets('takeoff heights', height) if isinstance(height, dict) else {n: height for n in self._vehicles}
        return self._each('takeoff', lambda v: v.takeoff(heights[v.name], duration, wait=False, timeout=timeout),
                          vehicles=list(heights), wait=wait)

    def goto(self, targets, wait=True, timeout=None):
        """targets: {name: (x, y, z[, yaw])} (or dicts x, y, z, yaw), for some or all vehicles.
        All are checked before any is sent; returns {name: FlyResult} (wait=False: Flights)."""
        targets = self._targets('goto targets', targets)
        checked = {n: convert.target(t, 'goto targets[%r]' % n) for n, t in targets.items()}
        return self._each('goto', lambda v: v.goto(*checked[v.name], wait=False, timeout=timeout),
                          vehicles=list(checked), wait=wait)

    def trajectory(self, points, wait=True, timeout=None):
        """points: {name: points} (see Vehicle.trajectory), for some or all vehicles."""
        points = self._targets('trajectory points', points)
        for n, p in points.items():
            try:
                convert.points(p)
            except InvalidArgument as e:
                raise InvalidArgument('trajectory points[%r]: %s' % (n, e))
        return self._each('trajectory', lambda v: v.trajectory(points[v.name], wait=False, timeout=timeout),
                          vehicles=list(points), wait=wait)

    def circle(self, radius, period, turns=1.0, wait=True, timeout=None):
        """Every vehicle flies a circle from its own goal (see Vehicle.circle)."""
        return self._each('circle', lambda v: v.circle(radius, period, turns, wait=False, timeout=timeout), wait=wait)

    def hold(self):
        return self._each('hold', lambda v: v.hold())

    def land(self, wait=True, timeout=60.0, now=False):
        return self._each('land', lambda v: v.land(wait=False, timeout=timeout, now=now), wait=wait)

    def emergency_stop(self, wait=True, timeout=5.0):
        """Sent to every vehicle, even when one fails."""
        return self._each('emergency_stop', lambda v: v.emergency_stop(wait=False, timeout=timeout), wait=wait)
