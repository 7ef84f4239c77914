"""Vehicle: one Kestrel vehicle over its ROS interface (namespace /<name>)."""
import collections
import math
import threading
import time

import actionlib
import rospy
from actionlib_msgs.msg import GoalStatus
from kestrel_msgs.msg import FlightStatus, FlyAction, FlyGoal
from kestrel_msgs.srv import Takeoff
from nav_msgs.msg import Odometry
from std_srvs.srv import Trigger

from . import convert
from .errors import Aborted, InvalidArgument, KestrelError, Refused, Timeout

#: The position and heading of the vehicle: world frame ENU [m], yaw [rad], stamp [s of ROS time].
Pose = collections.namedtuple('Pose', 'x y z yaw stamp')

POSE_SOURCES = {'ground_truth': 'ground_truth/odometry', 'estimate': 'estimate/odometry'}
_SERVICES = (('arm', Trigger), ('disarm', Trigger), ('takeoff_to', Takeoff), ('hold', Trigger),
             ('land', Trigger), ('land_now', Trigger), ('emergency_stop', Trigger))
_POLL_S = 0.01           # wall-clock polling period of every wait
_STATUS_HISTORY = 20000  # statuses kept for the waits (10 Hz of sim time: half an hour)

_GOAL_STATES = {v: k for k, v in vars(GoalStatus).items() if isinstance(v, int) and k.isupper()}


def ensure_node(name='kestrel_py'):
    """Starts a rospy node (anonymous) unless this process already has one. From a thread
    other than the main one, without rospy's signal handlers (Python allows them only there)."""
    if not rospy.core.is_initialized():
        rospy.init_node(name, anonymous=True,
                        disable_signals=threading.current_thread() is not threading.main_thread())


class _Wait:
    """A command sent whose end is awaited in the status: .wait() returns the last
    FlightStatus once the state is `target`, raises Aborted when a `fail` state comes
    (after `started_by`, when given), Timeout when it takes longer than `timeout`."""

    def __init__(self, vehicle, call, seq0, target, timeout, started_by=None, fail=()):
        self.vehicle, self.call, self.seq0 = vehicle, call, seq0
        self.target, self.timeout, self.started_by, self.fail = target, timeout, started_by, set(fail)
        self._cursor, self._started = seq0, started_by is None

    def _check(self):
        for seq, msg in self.vehicle._statuses_after(self._cursor):
            self._cursor = seq
            if msg.state == self.target and self._started:
                return msg
            if msg.state == self.started_by:
                self._started = True
            elif msg.state in self.fail and self._started:
                raise Aborted(self.vehicle.name, self.call, 'the vehicle became %s before it was %s (status message: %s)'
                              % (msg.state, self.target, msg.message or '-'))
        return None

    def wait(self, timeout=None):
        t = self.timeout if timeout is None else convert.positive(timeout, 'timeout')
        status = self.vehicle._wait(self.call, self._check, t, 'state %s' % self.target)
        self.vehicle._sync_pose(self.call, status.header.stamp)
        return status


class Flight:
    """A fly-action goal (goto or trajectory). .wait() returns the FlyResult once it
    succeeded; raises Refused (refused before it flew: the node's reason), Aborted
    (stopped in flight, replaced by a newer goal, cancelled) or Timeout (the goal is
    then cancelled: the vehicle holds). .feedback is the last FlyFeedback (progress
    0..1, time_left, tracking_error, distance_to_go), .done whether it has ended,
    .cancel() holds."""

    def __init__(self, vehicle, call, goal, timeout, on_progress):
        self.vehicle, self.call, self.timeout = vehicle, call, timeout
        self.feedback = None
        self.result = None
        self.goal_state = None
        self.status_text = ''
        self._on_progress = on_progress
        self._ended = threading.Event()
        self._gh = vehicle._fly.send_goal(goal, transition_cb=self._on_transition, feedback_cb=self._on_feedback)

    @property
    def done(self):
        return self._ended.is_set()

    def _on_feedback(self, gh, fb):
        self.feedback = fb
        if self._on_progress is not None:
            try:
                self._on_progress(fb)
            except Exception as e:  # a user callback must not stop actionlib's thread
                rospy.logerr('%s: %s: on_progress raised %r', self.vehicle.name, self.call, e)

    def _on_transition(self, gh):
        if gh.get_comm_state() == actionlib.CommState.DONE and not self._ended.is_set():
            self.goal_state = gh.get_goal_status()
            self.result = gh.get_result()
            self.status_text = gh.get_goal_status_text()
            self.ended_at = rospy.get_rostime()
            self._ended.set()

    def cancel(self):
        """Cancels the goal: the node holds where the vehicle is (as hold)."""
        if not self._ended.is_set():
            self._gh.cancel()

    def wait(self, timeout=None):
        t = self.timeout if timeout is None else convert.positive(timeout, 'timeout')
        try:
            self.vehicle._wait(self.call, self._ended.is_set, t, 'the end of the fly action')
        except Timeout:
            self.cancel()
            raise
        name = self.vehicle.name
        r = self.result
        message = r.message if r is not None and r.message else self.status_text
        if self.goal_state == GoalStatus.SUCCEEDED:
            self.vehicle._sync_pose(self.call, self.ended_at)
            return r
        if self.goal_state in (GoalStatus.ABORTED, GoalStatus.REJECTED) and (r is None or math.isnan(r.final_error)):
            raise Refused(name, self.call, message)
        raise Aborted(name, self.call, '%s (%s)' % (message, _GOAL_STATES.get(self.goal_state, self.goal_state)),
                      None if r is None or math.isnan(r.final_error) else r.final_error)


class Vehicle:
    """One vehicle, by its ROS namespace: Vehicle("ardrone") talks to /ardrone/*.

    Starts a rospy node if the process has none. Waits up to connect_timeout seconds
    of wall time for the vehicle's services, its first status, its odometry and the
    fly action server (Timeout naming the vehicle otherwise).

    pose_source: 'ground_truth' (the simulator's truth, ground_truth/odometry; the
    default) or 'estimate' (the predictor's estimate/odometry, what a real vehicle has).

    Every wait is in ROS time (sim time under /use_sim_time), guarded by the wall
    clock: a wait of T s of ROS time gives up after wall_guard_factor * T +
    wall_guard_min s of wall time whatever the ROS clock does (Timeout).
    """

    def __init__(self, name, pose_source='ground_truth', connect_timeout=15.0,
                 wall_guard_factor=2.0, wall_guard_min=10.0):
        self.ns = convert.namespace(name)
        self.name = self.ns[1:]
        if pose_source not in POSE_SOURCES:
            raise InvalidArgument('pose_source: expected one of %s, got %r' % (', '.join(sorted(POSE_SOURCES)), pose_source))
        self.pose_source = pose_source
        connect_timeout = convert.positive(connect_timeout, 'connect_timeout')
        self.wall_guard_factor = convert.positive(wall_guard_factor, 'wall_guard_factor')
        self.wall_guard_min = convert.number(wall_guard_min, 'wall_guard_min')
        ensure_node()
        self._cv = threading.Condition()
        self._statuses = collections.deque(maxlen=_STATUS_HISTORY)
        self._seq = 0
        self._status = None
        self._odom = None
        deadline = time.monotonic() + connect_timeout
        self._srv = {}
        for srv, kind in _SERVICES:
            full = '%s/%s' % (self.ns, srv)
            try:
                rospy.wait_for_service(full, timeout=max(0.01, deadline - time.monotonic()))
            except rospy.ROSException:
                raise Timeout(self.name, 'connect', 'service %s did not appear within %g s of wall time: is a vehicle '
                              '"%s" launched (launch/chain.launch vehicle:=%s)?' % (full, connect_timeout, self.name, self.name))
            self._srv[srv] = rospy.ServiceProxy(full, kind)
        self._subs = [rospy.Subscriber(self.ns + '/status', FlightStatus, self._on_status, queue_size=1000),
                      rospy.Subscriber('%s/%s' % (self.ns, POSE_SOURCES[pose_source]), Odometry, self._on_odom, queue_size=1)]
        with self._cv:
            while self._status is None or self._odom is None:
                left = deadline - time.monotonic()
                if left <= 0 or rospy.is_shutdown():
                    missing = ' and '.join(t for t, m in (('status', self._status), (POSE_SOURCES[pose_source], self._odom))
                                           if m is None)
                    raise Timeout(self.name, 'connect', 'no %s message on %s within %g s of wall time'
                                  % (missing, self.ns, connect_timeout))
                self._cv.wait(min(left, 0.1))
        self._fly = actionlib.ActionClient(self.ns + '/fly', FlyAction)
        while not self._fly.wait_for_server(rospy.Duration(0.5)):
            if time.monotonic() > deadline or rospy.is_shutdown():
                raise Timeout(self.name, 'connect', 'the fly action server %s/fly did not answer within %g s of wall time'
                              % (self.ns, connect_timeout))

    def __repr__(self):
        return 'Vehicle(%r, state=%r)' % (self.name, self.state)

    # --- what the vehicle says ---------------------------------------------------
    def _on_status(self, msg):
        with self._cv:
            self._seq += 1
            self._statuses.append((self._seq, msg))
            self._status = msg
            self._cv.notify_all()

    def _on_odom(self, msg):
        with self._cv:
            self._odom = msg
            self._cv.notify_all()

    def _statuses_after(self, seq):
        with self._cv:
            out = []
            for s, m in reversed(self._statuses):  # newest first, stop at the first seen
                if s <= seq:
                    break
                out.append((s, m))
        out.reverse()
        return out

    def _mark(self):
        with self._cv:
            return self._seq

    @property
    def status(self):
        """The last kestrel_msgs/FlightStatus received (latched, 10 Hz of sim time and on change)."""
        with self._cv:
            return self._status

    @property
    def state(self):
        """The supervisor's state: landed, armed, taking_off, flying, landing or emergency."""
        return self.status.state

    @property
    def pose(self):
        """Pose(x, y, z, yaw, stamp) from the odometry chosen by pose_source (default: the
        simulator's ground truth), world frame ENU. Odometry is published at 50 Hz of sim time;
        in lockstep it is drained on the wall clock, so about one message every 0.1 s of sim
        time arrives (stamp says when the pose was true)."""
        with self._cv:
            o = self._odom
        p = o.pose.pose.position
        return Pose(p.x, p.y, p.z, convert.quaternion_yaw(o.pose.pose.orientation), o.header.stamp.to_sec())

    # --- waiting -------------------------------------------------------------------
    def _wait(self, call, check, timeout, what):
        """Polls check() every 10 ms of wall time until it returns something true (returned);
        Timeout after `timeout` s of ROS time or the wall-clock guard."""
        t0 = rospy.get_rostime()
        w0 = time.monotonic()
        guard = self.wall_guard_factor * timeout + self.wall_guard_min
        while True:
            r = check()
            if r:
                return r
            if rospy.is_shutdown():
                raise KestrelError('%s: %s: ROS is shutting down (waiting for %s)' % (self.name, call, what))
            ros_s = (rospy.get_rostime() - t0).to_sec()
            wall_s = time.monotonic() - w0
            if ros_s > timeout:
                raise Timeout(self.name, call, '%s not reached within %g s of ROS time (state %s)'
                              % (what, timeout, self.state))
            if wall_s > guard:
                raise Timeout(self.name, call, 'wall-clock guard: %s not reached after %.1f s of wall time, in which '
                              'ROS time advanced %.2f s of the %g s timeout: is the simulator (/clock) running?'
                              % (what, wall_s, ros_s, timeout))
            time.sleep(_POLL_S)

    def _sync_pose(self, call, stamp):
        """Waits until the odometry is at least as recent as `stamp` (a rospy.Time), so that
        .pose after a call that returned is the pose of that moment or later (the odometry
        and the status arrive on different topics)."""
        def fresh():
            with self._cv:
                return self._odom.header.stamp >= stamp
        self._wait(call, fresh, 2.0, '%s odometry at %.3f s' % (POSE_SOURCES[self.pose_source], stamp.to_sec()))

    def _call(self, srv, **kw):
        try:
            return self._srv[srv](**kw)
        except (rospy.ServiceException, rospy.ROSException) as e:
            raise KestrelError('%s: %s: the service call %s/%s failed: %s' % (self.name, srv, self.ns, srv, e))

    def _trigger(self, call, srv=None):
        r = self._call(srv or call)
        if not r.success:
            raise Refused(self.name, call, r.message)
        return r.message

    # --- commands ------------------------------------------------------------------
    def arm(self, wait=True, timeout=5.0):
        """Rotors to idle on the ground (landed and at rest only). Waits for state armed."""
        timeout = convert.positive(timeout, 'timeout')
        w = _Wait(self, 'arm', self._mark(), 'armed', timeout)
        self._trigger('arm')
        return w.wait() if wait else w

    def disarm(self, wait=True, timeout=5.0):
        """Rotors stopped (armed on the ground only). Waits for state landed."""
        timeout = convert.positive(timeout, 'timeout')
        w = _Wait(self, 'disarm', self._mark(), 'landed', timeout)
        self._trigger('disarm')
        return w.wait() if wait else w

    def takeoff(self, height=1.0, duration=0.0, wait=True, timeout=None):
        """Takes off to `height` m above the ground, the climb lasting `duration` s (0: at
        supervisor.climb_rate) through takeoff_to; arms from landed. Waits until the state is
        flying (settled at the height); timeout=None: duration + 30 s of ROS time."""
        height = convert.number(height, 'height')
        duration = convert.number(duration, 'duration')
        timeout = duration + 30.0 if timeout is None else convert.positive(timeout, 'timeout')
        w = _Wait(self, 'takeoff', self._mark(), 'flying', timeout, started_by='taking_off',
                  fail=('landing', 'landed', 'emergency'))
        r = self._call('takeoff_to', height=height, duration=duration)
        if not r.success:
            raise Refused(self.name, 'takeoff', r.message)
        return w.wait() if wait else w

    def _fly_goal(self, call, goal, wait, timeout, on_progress):
        f = Flight(self, call, goal, timeout, on_progress)
        return f.wait() if wait else f

    def goto(self, x, y, z, yaw=0.0, wait=True, timeout=None, on_progress=None):
        """Flies to (x, y, z) [m, world] with `yaw` [rad] through the fly action (a rest-to-rest
        quintic, supervisor.fly_speed / fly_accel). wait=True: returns the FlyResult once the
        vehicle is at the point (supervisor.arrival_tolerance); wait=False: returns the Flight at
        once. on_progress(feedback) is called with each FlyFeedback. timeout=None: 30 s + 4 s per
        metre from the current goal, of ROS time."""
        x, y, z, yaw = convert.target((x, y, z, yaw))
        if timeout is None:
            g = self.status.goal
            timeout = 30.0 + 4.0 * math.sqrt((x - g.x) ** 2 + (y - g.y) ** 2 + (z - g.z) ** 2)
        else:
            timeout = convert.positive(timeout, 'timeout')
        goal = FlyGoal(type=FlyGoal.GOTO)
        goal.position.x, goal.position.y, goal.position.z = x, y, z
        goal.yaw = yaw
        return self._fly_goal('goto', goal, wait, timeout, on_progress)

    def trajectory(self, points, wait=True, timeout=None, on_progress=None):
        """Flies through timed points with the fly action (TRAJECTORY: as command/trajectory,
        piecewise quintic Hermite). points: (t, x, y, z[, yaw]) tuples or dicts with t, x, y, z
        (or position), optional yaw, velocity and acceleration (3 numbers, or 4 with the yaw
        rate / acceleration). The last point must be at rest. wait as goto; timeout=None: the
        last point's time + 30 s of ROS time."""
        msg = convert.to_trajectory(points)
        last_t = msg.points[-1].time_from_start.to_sec()
        timeout = last_t + 30.0 if timeout is None else convert.positive(timeout, 'timeout')
        goal = FlyGoal(type=FlyGoal.TRAJECTORY, trajectory=msg)
        return self._fly_goal('trajectory', goal, wait, timeout, on_progress)

    def circle(self, radius, period, turns=1.0, wait=True, timeout=None, on_progress=None):
        """Flies `turns` counter-clockwise turns of a circle of `radius` m, `period` s a turn,
        from the current goal (on the circle; the centre is the goal - (radius, 0, 0)) at its
        height and yaw, starting and ending at rest there (convert.circle_points; flown as
        trajectory()). wait and timeout as trajectory()."""
        g = self.status
        pts = convert.circle_points((g.goal.x, g.goal.y, g.goal.z), g.goal_yaw, radius, period, turns)
        return self.trajectory(pts, wait=wait, timeout=timeout, on_progress=on_progress)

    def hold(self):
        """Stops where the vehicle is (flying only); ends a goto or trajectory in progress
        (its wait raises Aborted). Returns the node's message."""
        return self._trigger('hold')

    def land(self, wait=True, timeout=60.0, now=False):
        """Descends at supervisor.descent_rate (now=True: land_now, faster) and disarms once
        still on the ground. Waits until the state is landed."""
        timeout = convert.positive(timeout, 'timeout')
        w = _Wait(self, 'land', self._mark(), 'landed', timeout, started_by='landing', fail=('emergency',))
        self._trigger('land', 'land_now' if now else 'land')
        return w.wait() if wait else w

    def emergency_stop(self, wait=True, timeout=5.0):
        """Cuts the motors now, in any state. Waits until the state is emergency (the vehicle
        then falls; a takeoff once at rest on the ground leaves it)."""
        timeout = convert.positive(timeout, 'timeout')
        w = _Wait(self, 'emergency_stop', self._mark(), 'emergency', timeout)
        self._trigger('emergency_stop')
        return w.wait() if wait else w

    def wait_until(self, predicate, timeout, what='the condition'):
        """Waits until predicate(vehicle) is true (ROS-time timeout, wall-clock guard)."""
        timeout = convert.positive(timeout, 'timeout')
        return self._wait('wait_until', lambda: predicate(self), timeout, what)
