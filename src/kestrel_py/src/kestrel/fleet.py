"""A fleet file (config/swarms/*.yaml, docs/swarm.md) -> the launch of every chain.

One YAML lists the vehicles: for each its name, its type (config/vehicles/TYPE.yaml
and config/controllers/TYPE.yaml), its start and optionally a scenario. The same file
gives kestrel.Swarm.from_yaml its names. Each vehicle becomes one include of
launch/chain.launch in its namespace, with:
  - slot = its index: every LCM port moved by slot x the links file's span, so no two
    chains share a link (kestrel_config/vehicle_identity.hpp);
  - publish_clock only for the first: one /clock;
  - peers = the others: their simulators keep one time in lockstep
    (kestrel_nodes/peer_clock.hpp) and the supervisors keep targets apart.
rviz gets one configuration with every vehicle's displays (rviz_config).
"""
import math
import os
import re
from xml.sax.saxutils import quoteattr

import yaml

from .errors import InvalidArgument

_NAME = re.compile(r'^[A-Za-z][A-Za-z0-9_]{0,31}$')
# What a vehicle entry of a fleet file may hold (kestrel.Swarm's options are the rest).
LAUNCH_KEYS = ('type', 'start', 'start_yaw_deg', 'scenario')
MAX_VEHICLES = 64


class FleetVehicle:
    def __init__(self, name, type_, start, start_yaw_deg, scenario, slot):
        self.name, self.type, self.start, self.start_yaw_deg = name, type_, start, start_yaw_deg
        self.scenario, self.slot = scenario, slot

    def __repr__(self):
        return 'FleetVehicle(%s, %s, %s, slot %d)' % (self.name, self.type, self.start, self.slot)


def check_name(name, where):
    """InvalidArgument unless name can be a vehicle's name (a ROS namespace, tf prefix and
    LCM channel prefix at once; as kestrel_config::checkVehicleName)."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise InvalidArgument('%s: the name must be a letter, then letters, digits or _ (at most 32), got %r'
                              % (where, name))


def _finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def parse_fleet(text, source='<yaml>', config_dir=None, min_start_separation=0.3):
    """The vehicles of a fleet file, in file order; InvalidArgument naming the
    field and its limit when anything is wrong (nothing is launched then)."""
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise InvalidArgument('%s: not YAML: %s' % (source, e))
    if not isinstance(doc, dict) or set(doc) - {'vehicles'} or not isinstance(doc.get('vehicles'), dict):
        raise InvalidArgument('%s: expected a mapping with one key, vehicles: {NAME: {type: ..., start: [x, y, z]}, ...}'
                              % source)
    entries = doc['vehicles']
    if not 1 <= len(entries) <= MAX_VEHICLES:
        raise InvalidArgument('%s: vehicles: %d given, expected 1 .. %d' % (source, len(entries), MAX_VEHICLES))
    fleet = []
    for slot, (name, opts) in enumerate(entries.items()):
        where = '%s: vehicles.%s' % (source, name)
        check_name(name, where)
        opts = {} if opts is None else opts
        if not isinstance(opts, dict):
            raise InvalidArgument('%s: expected a mapping (type, start, start_yaw_deg, scenario), got %r' % (where, opts))
        type_ = opts.get('type', 'ardrone')
        if not isinstance(type_, str) or not _NAME.match(type_):
            raise InvalidArgument('%s.type: expected a vehicle type such as ardrone, got %r' % (where, type_))
        if config_dir is not None:
            for kind in ('vehicles', 'controllers'):
                path = os.path.join(config_dir, kind, type_ + '.yaml')
                if not os.path.isfile(path):
                    raise InvalidArgument('%s.type: %s has no %s' % (where, type_, path))
        start = opts.get('start', [0.0, 0.0, 0.0])
        if not isinstance(start, list) or len(start) != 3 or not all(_finite(v) for v in start):
            raise InvalidArgument('%s.start: expected [x, y, z], three finite numbers [m], got %r' % (where, start))
        yaw = opts.get('start_yaw_deg', 0.0)
        if not _finite(yaw) or abs(yaw) > 360.0:
            raise InvalidArgument('%s.start_yaw_deg: expected a number in [-360, 360], got %r' % (where, yaw))
        scenario = opts.get('scenario', '')
        if not isinstance(scenario, str):
            raise InvalidArgument('%s.scenario: expected a file name, got %r' % (where, scenario))
        if scenario and config_dir is not None and not os.path.isabs(scenario):
            scenario = os.path.join(config_dir, 'scenarios', scenario)
        if scenario and not os.path.isfile(scenario):
            raise InvalidArgument('%s.scenario: no file %s' % (where, scenario))
        fleet.append(FleetVehicle(name, type_, [float(v) for v in start], float(yaw), scenario, slot))
    for i, a in enumerate(fleet):
        for b in fleet[i + 1:]:
            d = math.dist(a.start, b.start)
            if d < min_start_separation:
                raise InvalidArgument('%s: vehicles.%s.start and vehicles.%s.start are %.3g m apart (at least %g m)'
                                      % (source, a.name, b.name, d, min_start_separation))
    return fleet


def load_fleet(path, config_dir=None):
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise InvalidArgument('fleet file %s: %s' % (path, e.strerror))
    return parse_fleet(text, path, config_dir)


def _arg(name, value):
    return '    <arg name=%s value=%s/>\n' % (quoteattr(name), quoteattr(str(value)))


def launch_xml(fleet, chain_launch, mode='lockstep', timing_dir='', extra=None, rviz_file='', tests=()):
    """The roslaunch XML of the whole fleet. extra: further chain.launch arguments
    given to every chain; rviz_file: an rviz configuration to start rviz with ('' none);
    tests: <test> elements (rostest) as (test_name, pkg, type, args, time_limit)."""
    out = ['<launch>\n']
    names = [v.name for v in fleet]
    for v in fleet:
        out.append('  <include file=%s>\n' % quoteattr(chain_launch))
        out.append(_arg('mode', mode))
        out.append(_arg('name', v.name))
        out.append(_arg('vehicle', v.type))
        out.append(_arg('slot', v.slot))
        out.append(_arg('start_position', '[%r, %r, %r]' % tuple(v.start)))
        out.append(_arg('start_yaw_deg', v.start_yaw_deg))
        out.append(_arg('publish_clock', 'true' if v.slot == 0 else 'false'))
        out.append(_arg('peers', ','.join(n for n in names if n != v.name)))
        if v.scenario:
            out.append(_arg('scenario', v.scenario))
        if timing_dir:
            out.append(_arg('timing_dir', os.path.join(timing_dir, v.name)))
        for k, val in sorted((extra or {}).items()):
            out.append(_arg(k, val))
        out.append('  </include>\n')
    if rviz_file:
        out.append('  <node pkg="rviz" type="rviz" name="rviz" args=%s/>\n' % quoteattr('-d ' + rviz_file))
    for name, pkg, type_, args, limit in tests:
        out.append('  <test test-name=%s pkg=%s type=%s args=%s time-limit=%s/>\n'
                   % (quoteattr(name), quoteattr(pkg), quoteattr(type_), quoteattr(args), quoteattr(str(limit))))
    out.append('</launch>\n')
    return ''.join(out)


_PER_VEHICLE = re.compile(r'/ardrone/|^ardrone/')


def _is_vehicle_display(d):
    return any(isinstance(v, str) and _PER_VEHICLE.search(v) for v in d.values())


def _renamed(value, name):
    if isinstance(value, str):
        return re.sub(r'^ardrone/', name + '/', value.replace('/ardrone/', '/' + name + '/'))
    if isinstance(value, dict):
        return {k: _renamed(v, name) for k, v in value.items()}
    if isinstance(value, list):
        return [_renamed(v, name) for v in value]
    return value


def rviz_config(template_text, names):
    """rviz/demo.rviz (written for a vehicle named ardrone) for the vehicles `names`:
    the shared displays (grid, tf) once, each vehicle's displays once per vehicle
    (named "NAME: ..."), rviz's 2D Nav Goal tool and the camera on the first vehicle."""
    doc = yaml.safe_load(template_text)
    vm = doc['Visualization Manager']
    displays = []
    for d in vm['Displays']:
        if not _is_vehicle_display(d):
            displays.append(d)
            continue
        for n in names:
            copy = _renamed(d, n)
            if len(names) > 1:
                copy['Name'] = '%s: %s' % (n, d.get('Name', ''))
            displays.append(copy)
    vm['Displays'] = displays
    vm['Tools'] = [_renamed(t, names[0]) for t in vm['Tools']]
    # The camera follows the first vehicle's frame (ThirdPersonFollower).
    vm['Views'] = _renamed(vm['Views'], names[0])
    return yaml.safe_dump(doc, default_flow_style=False, sort_keys=False)
