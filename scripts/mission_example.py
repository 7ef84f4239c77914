#!/usr/bin/env python3
"""An example mission with the Python API (module kestrel, src/kestrel_py; docs/python.md):
arm, take off to 1.5 m in 3 s, three go-tos, a circle, land; each call returns once its
state is reached (a refusal raises kestrel.Refused with the vehicle's reason).

    source scripts/env.sh
    scripts/launch launch/chain.launch mode:=realtime &     # or lockstep
    scripts/launch --attach scripts/mission_example.py [--vehicle ardrone] [--side 1.0] [--radius 0.5]

Exit status 0 when the mission ended landed; 1 (with the reason) otherwise.
"""
import argparse
import sys

import rospy
import kestrel


def fly(v, side, radius):
    v.arm()
    print('%s: armed' % v.name, flush=True)
    v.takeoff(1.5, 3.0)
    print('%s: flying at z = %.2f m' % (v.name, v.pose.z), flush=True)
    for x, y in [(side, 0.0), (side, side), (0.0, side)]:
        r = v.goto(x, y, 1.5, yaw=0.0)
        print('%s: at (%.1f, %.1f, 1.5), %.3f m from it' % (v.name, x, y, r.final_error), flush=True)
    # one turn of a circle from here (its centre radius m in -x), 6 s a turn, back at rest here
    r = v.circle(radius, 6.0)
    print('%s: circle of %.2f m flown, %.3f m from its end' % (v.name, radius, r.final_error), flush=True)
    v.land()
    print('%s: landed' % v.name, flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--vehicle', default='ardrone', help='the vehicle\'s ROS namespace (default: ardrone)')
    parser.add_argument('--side', type=float, default=1.0, help='the go-tos\' square side [m] (default: 1.0)')
    parser.add_argument('--radius', type=float, default=0.5, help='the circle\'s radius [m] (default: 0.5)')
    args = parser.parse_args(rospy.myargv()[1:])
    rospy.init_node('mission_example', anonymous=True)
    try:
        v = kestrel.Vehicle(args.vehicle, connect_timeout=60.0)
    except kestrel.KestrelError as e:
        print('mission_example: %s' % e, file=sys.stderr)
        return 1
    try:
        fly(v, args.side, args.radius)
    except kestrel.KestrelError as e:
        print('mission_example: %s' % e, file=sys.stderr)
        if v.state in ('flying', 'taking_off'):
            print('mission_example: landing', file=sys.stderr)
            try:
                v.land()
            except kestrel.KestrelError as e2:
                print('mission_example: %s' % e2, file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
