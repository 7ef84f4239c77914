"""The flights of a spec: every combination of the axes' values (grid), or samples
drawn uniformly from their ranges with the spec's seed (random). A flight's id is a
hash of its inputs, so a restarted sweep recognises the flights it already has."""
import dataclasses
import hashlib
import itertools
import json

import numpy as np


@dataclasses.dataclass
class Flight:
    id: str
    inputs: dict   # dotted path -> value


def flight_id(inputs):
    text = json.dumps(inputs, sort_keys=True)
    return hashlib.sha1(text.encode()).hexdigest()[:16]


def expand(spec):
    paths = [a.path for a in spec.axes]
    if spec.design == 'grid':
        combos = itertools.product(*[a.values for a in spec.axes])
    else:
        rng = np.random.default_rng(spec.seed)
        combos = ([float(rng.uniform(a.low, a.high)) for a in spec.axes] for _ in range(spec.samples))
    flights = []
    for values in combos:
        inputs = dict(zip(paths, values))
        flights.append(Flight(flight_id(inputs), inputs))
    return flights
