"""The exceptions of the kestrel API. Every one is a KestrelError."""


class KestrelError(Exception):
    """Base class of every error the kestrel API raises."""


class InvalidArgument(KestrelError, ValueError):
    """An argument is malformed (not a number, not finite, wrong shape); nothing was sent."""


class Refused(KestrelError):
    """The vehicle refused a command; `message` is the node's own reason, word for word.

    Attributes: vehicle (name), call (e.g. 'goto'), message (the node's reply).
    """

    def __init__(self, vehicle, call, message):
        self.vehicle = vehicle
        self.call = call
        self.message = message
        super().__init__('%s: %s refused: %s' % (vehicle, call, message))


class Aborted(KestrelError):
    """A command was accepted but did not complete (the fly action aborted or was
    pre-empted, or the vehicle left the state the wait expected, e.g. an emergency
    stop during a takeoff). Attributes: vehicle, call, message, final_error (m, or None)."""

    def __init__(self, vehicle, call, message, final_error=None):
        self.vehicle = vehicle
        self.call = call
        self.message = message
        self.final_error = final_error
        super().__init__('%s: %s aborted: %s' % (vehicle, call, message))


class Timeout(KestrelError):
    """A wait ran out: `timeout` seconds of ROS time, or the wall-clock guard (sim time
    not advancing), or a vehicle whose services never appeared. Attributes: vehicle,
    call, message."""

    def __init__(self, vehicle, call, message):
        self.vehicle = vehicle
        self.call = call
        self.message = message
        super().__init__('%s: %s: %s' % (vehicle, call, message))


class SwarmError(KestrelError):
    """One or more vehicles of a Swarm failed a call; `errors` maps each failing
    vehicle's name to its exception (Refused, Aborted, Timeout, ...)."""

    def __init__(self, call, errors):
        self.call = call
        self.errors = dict(errors)
        parts = '; '.join('%s' % e for _, e in sorted(self.errors.items()))
        super().__init__('swarm %s failed for %d vehicle(s): %s' % (call, len(self.errors), parts))
