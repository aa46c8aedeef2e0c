"""SymPy's own Kane's-method derivation and linearization of the Whipple
bicycle (sympy/physics/mechanics/tests/test_kane3.py, test_bicycle): the
anchor of `derive verify` in BENCHMARKS.md. Runs the test as SymPy ships
it and prints the wall time in seconds."""

import time

from sympy.physics.mechanics.tests import test_kane3

start = time.perf_counter()
test_kane3.test_bicycle()
print(time.perf_counter() - start)
