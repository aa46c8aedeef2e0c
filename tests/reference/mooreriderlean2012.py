#!/usr/bin/env python3
"""BicycleParameters' leaning-rider model (MooreRiderLean2012Model, whose
linear equations were extracted from the code of Moore's 2012
dissertation: numbers only) on its one published parameter set, Jason on
the Browser, for the first-principles derivation's test: the parameters,
the steer axis tilt its model computes from them, and its state matrix
reduced to (roll q4, steer q7, rider lean q9, and their rates) at a few
speeds, without and with de Lorenzo's passive lean stiffness and damping
(k9 = 128 N m/rad, c9 = 50 N m s/rad).

    python3 tests/reference/mooreriderlean2012.py > tests/reference/mooreriderlean2012-browserjason.json

needs `pip install bicycleparameters` (written with 1.5.2)."""

import json

import bicycleparameters
import numpy as np
from bicycleparameters.models import MooreRiderLean2012Model
from bicycleparameters.parameter_dicts import mooreriderlean2012_browser_jason
from bicycleparameters.parameter_sets import MooreRiderLean2012ParameterSet
from dtk.bicycle import pitch_from_roll_and_steer

KEEP = [3, 5, 7, 8, 10, 11]  # q4, q7, q9, u4, u7, u9 of its 12 states
SPEEDS = [0.0, 1.0, 2.5, 4.0, 5.5, 7.0, 10.0]

cases = []
for c9, k9 in [(0.0, 0.0), (50.0, 128.0)]:
    values = dict(mooreriderlean2012_browser_jason, c9=c9, k9=k9)
    model = MooreRiderLean2012Model(MooreRiderLean2012ParameterSet(values))
    states = []
    for v in SPEEDS:
        a, _ = model.form_state_space_matrices(v=v)
        states.append(a[np.ix_(KEEP, KEEP)].tolist())
    cases.append({"parameters": values, "speeds": SPEEDS, "reduced_state_matrices": states})

p = mooreriderlean2012_browser_jason
lam = pitch_from_roll_and_steer(0.0, 0.0, p["rf"], p["rr"], p["d1"], p["d2"], p["d3"])
print(json.dumps({
    "source": "bicycleparameters " + bicycleparameters.__version__
              + ", MooreRiderLean2012Model, parameter_dicts.mooreriderlean2012_browser_jason",
    "states": ["q4", "q7", "q9", "u4", "u7", "u9"],
    "lambda": lam,
    "cases": cases,
}, indent=1))
