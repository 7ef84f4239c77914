"""kestrel: fly Kestrel vehicles from Python (rospy).

    import kestrel
    v = kestrel.Vehicle("ardrone")     # the ROS namespace /ardrone
    v.takeoff(1.0, 3.0)                # waits until flying at 1 m
    v.goto(1.0, 0.0, 1.0)              # the fly action; waits until there
    v.land()                           # waits until landed

Reference: docs/python.md.
"""
from .errors import Aborted, InvalidArgument, KestrelError, Refused, SwarmError, Timeout
from .vehicle import Flight, Pose, Vehicle, ensure_node
from .swarm import Swarm

__all__ = ['Aborted', 'Flight', 'InvalidArgument', 'KestrelError', 'Pose', 'Refused', 'Swarm', 'SwarmError',
           'Timeout', 'Vehicle', 'ensure_node']
