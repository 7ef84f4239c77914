"""Argument checks and message conversion: pure Python, no ROS master needed.

Everything here raises InvalidArgument (a ValueError) naming the argument and
what was wrong with it; nothing here talks to a node.
"""
import math
import numbers
import re

import rospy
from geometry_msgs.msg import Quaternion, Transform, Twist, Vector3
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

from .errors import InvalidArgument

# The limits command/trajectory and the fly action check on the node
# (docs/architecture.md, "Standard inputs"); checked here too so that a list
# that can never fly is refused before it is sent.
MAX_POINTS = 1000
MAX_TIME_S = 3600.0

_NAME = re.compile(r'^[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*$')
_POINT_KEYS = {'t', 'x', 'y', 'z', 'yaw', 'position', 'velocity', 'acceleration'}
_TARGET_KEYS = {'x', 'y', 'z', 'yaw'}


def number(value, what):
    """value as a finite float; InvalidArgument when it is not a real number or not finite."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidArgument('%s: expected a finite number, got %r (%s)' % (what, value, type(value).__name__))
    v = float(value)
    if not math.isfinite(v):
        raise InvalidArgument('%s: expected a finite number, got %r' % (what, value))
    return v


def positive(value, what):
    """A finite number > 0 (timeouts)."""
    v = number(value, what)
    if v <= 0.0:
        raise InvalidArgument('%s: expected a number > 0, got %r' % (what, value))
    return v


def namespace(name):
    """The ROS namespace of a vehicle name: 'ardrone' or '/ardrone' -> '/ardrone'."""
    if not isinstance(name, str):
        raise InvalidArgument('vehicle name: expected a string such as "ardrone", got %r' % (name,))
    bare = name.strip('/')
    if not _NAME.match(bare):
        raise InvalidArgument('vehicle name %r: expected a ROS name (a letter, then letters, digits, '
                              'underscores; "/" between parts)' % (name,))
    return '/' + bare


def _sequence(value, what, sizes):
    if isinstance(value, (str, bytes)) or not hasattr(value, '__len__') or not hasattr(value, '__getitem__'):
        raise InvalidArgument('%s: expected a sequence of %s numbers, got %r'
                              % (what, ' or '.join(str(s) for s in sizes), value))
    if len(value) not in sizes:
        raise InvalidArgument('%s: expected %s numbers, got %d: %r'
                              % (what, ' or '.join(str(s) for s in sizes), len(value), value))
    return [number(v, '%s[%d]' % (what, i)) for i, v in enumerate(value)]


def target(value, what='target'):
    """A go-to target (x, y, z[, yaw]) or {'x':, 'y':, 'z':[, 'yaw':]} -> (x, y, z, yaw)."""
    if isinstance(value, dict):
        unknown = set(value) - _TARGET_KEYS
        if unknown:
            raise InvalidArgument('%s: unknown key(s) %s (expected x, y, z, yaw)' % (what, ', '.join(sorted(map(str, unknown)))))
        missing = [k for k in ('x', 'y', 'z') if k not in value]
        if missing:
            raise InvalidArgument('%s: missing key(s) %s' % (what, ', '.join(missing)))
        return tuple(number(value.get(k, 0.0), '%s.%s' % (what, k)) for k in ('x', 'y', 'z', 'yaw'))
    v = _sequence(value, what, (3, 4))
    return tuple(v + [0.0] * (4 - len(v)))


def point(value, index):
    """One trajectory point -> dict t, position (3), yaw, velocity (4: linear + yaw rate or
    None), acceleration (4 or None). Accepted: (t, x, y, z[, yaw]) or a dict with t and either
    x, y, z or position, and optional yaw, velocity, acceleration (3 or 4 numbers each: the
    fourth is the yaw rate / yaw acceleration)."""
    what = 'points[%d]' % index
    if isinstance(value, dict):
        unknown = set(value) - _POINT_KEYS
        if unknown:
            raise InvalidArgument('%s: unknown key(s) %s (expected t, x, y, z or position, yaw, velocity, acceleration)'
                                  % (what, ', '.join(sorted(map(str, unknown)))))
        if 't' not in value:
            raise InvalidArgument('%s: missing key t (the time from the start [s])' % what)
        t = number(value['t'], what + '.t')
        if 'position' in value:
            if any(k in value for k in ('x', 'y', 'z')):
                raise InvalidArgument('%s: give either position or x, y, z, not both' % what)
            pos = _sequence(value['position'], what + '.position', (3,))
        else:
            missing = [k for k in ('x', 'y', 'z') if k not in value]
            if missing:
                raise InvalidArgument('%s: missing key(s) %s (or position)' % (what, ', '.join(missing)))
            pos = [number(value[k], '%s.%s' % (what, k)) for k in ('x', 'y', 'z')]
        yaw = number(value.get('yaw', 0.0), what + '.yaw')
        vel = acc = None
        if value.get('velocity') is not None:
            vel = _sequence(value['velocity'], what + '.velocity', (3, 4))
            vel += [0.0] * (4 - len(vel))
        if value.get('acceleration') is not None:
            acc = _sequence(value['acceleration'], what + '.acceleration', (3, 4))
            acc += [0.0] * (4 - len(acc))
        return {'t': t, 'position': pos, 'yaw': yaw, 'velocity': vel, 'acceleration': acc}
    v = _sequence(value, what + ' (t, x, y, z[, yaw])', (4, 5))
    return {'t': v[0], 'position': v[1:4], 'yaw': v[4] if len(v) == 5 else 0.0,
            'velocity': None, 'acceleration': None}


def points(values):
    """A list of trajectory points (see point()) -> list of dicts; checks the count and the times
    (not negative, strictly increasing, the last at most 3600 s)."""
    if isinstance(values, (str, bytes, dict)) or not hasattr(values, '__iter__'):
        raise InvalidArgument('points: expected a list of (t, x, y, z[, yaw]) or dicts, got %r' % (values,))
    out = [point(p, i) for i, p in enumerate(values)]
    if not out:
        raise InvalidArgument('points: expected at least one point, got none')
    if len(out) > MAX_POINTS:
        raise InvalidArgument('points: at most %d points, got %d' % (MAX_POINTS, len(out)))
    for i, p in enumerate(out):
        if p['t'] < 0.0:
            raise InvalidArgument('points[%d].t: expected >= 0 s, got %g' % (i, p['t']))
        if i > 0 and p['t'] <= out[i - 1]['t']:
            raise InvalidArgument('points[%d].t: times must increase strictly, got %g after %g'
                                  % (i, p['t'], out[i - 1]['t']))
    if out[-1]['t'] > MAX_TIME_S:
        raise InvalidArgument('points[%d].t: the last point at most %g s, got %g'
                              % (len(out) - 1, MAX_TIME_S, out[-1]['t']))
    return out


def yaw_quaternion(yaw):
    """The rotation by yaw about z, as a geometry_msgs/Quaternion."""
    return Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * yaw), w=math.cos(0.5 * yaw))


def quaternion_yaw(q):
    """The ZYX heading of a geometry_msgs/Quaternion (as the nodes read it)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _twist(v):
    return Twist(linear=Vector3(v[0], v[1], v[2]), angular=Vector3(0.0, 0.0, v[3]))


def to_trajectory(values):
    """A list of points (see point()) -> trajectory_msgs/MultiDOFJointTrajectory in frame
    'world', as command/trajectory and the fly action read it: per point transforms[0],
    velocities[0] and accelerations[0] (left empty when a point gives none: zero on the node)."""
    msg = MultiDOFJointTrajectory()
    msg.header.frame_id = 'world'
    msg.joint_names = ['base_link']
    for p in points(values):
        q = MultiDOFJointTrajectoryPoint()
        x, y, z = p['position']
        q.transforms = [Transform(translation=Vector3(x, y, z), rotation=yaw_quaternion(p['yaw']))]
        if p['velocity'] is not None or p['acceleration'] is not None:
            q.velocities = [_twist(p['velocity'] or [0.0] * 4)]
            q.accelerations = [_twist(p['acceleration'] or [0.0] * 4)]
        q.time_from_start = rospy.Duration.from_sec(p['t'])
        msg.points.append(q)
    return msg


def circle_points(start, yaw, radius, period, turns=1.0, per_turn=8):
    """Timed points (dicts, as trajectory() takes them) of `turns` counter-clockwise turns of
    a circle of `radius` [m] in `period` [s] per turn, in the horizontal plane of `start`
    (x, y, z), which is on the circle at angle 0 (the centre is start - (radius, 0, 0)).
    Between the points the node's quintic Hermite meets each point's tangential velocity
    (radius x rate) and centripetal acceleration; the first segment speeds up from rest and
    the last slows down to rest at the start again, each over twice the time of the others."""
    radius = positive(radius, 'radius')
    period = positive(period, 'period')
    turns = positive(turns, 'turns')
    if radius > 10.0:
        raise InvalidArgument('radius: expected at most 10 m, got %r' % (radius,))
    k_total = int(round(turns * per_turn))
    if k_total < 2 or abs(k_total - turns * per_turn) > 1e-9:
        raise InvalidArgument('turns: expected a multiple of 1/%d of a turn (at least 2/%d), got %r'
                              % (per_turn, per_turn, turns))
    x0, y0, z0 = target(tuple(start) + (yaw,))[:3]
    cx, cy = x0 - radius, y0
    w = 2.0 * math.pi / period
    step = 2.0 * math.pi / per_turn
    out, t = [], 0.0
    for k in range(1, k_total + 1):
        a = k * step
        t += (2.0 if k in (1, k_total) else 1.0) * step / w
        p = {'t': t, 'x': cx + radius * math.cos(a), 'y': cy + radius * math.sin(a), 'z': z0, 'yaw': yaw}
        if k < k_total:
            p['velocity'] = [-radius * w * math.sin(a), radius * w * math.cos(a), 0.0]
            p['acceleration'] = [-radius * w * w * math.cos(a), -radius * w * w * math.sin(a), 0.0]
        out.append(p)
    return out
