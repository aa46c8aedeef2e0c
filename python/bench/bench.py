"""whipple from Python beside BicycleParameters, measured in the same run:
an eigenvalue sweep of 1001 speeds (target ≥ 50× faster than
BicycleParameters' ``eig``), ``canonical()`` (≥ 20× faster than its
``benchmark_par_to_canonical``), and ``canonical_many`` on 10⁶ bicycles
(≤ 1 s). Run: ``python python/bench/bench.py``."""

import os
import time

import numpy as np

import whipple


def median_seconds(f, repeat=7, number=1):
    samples = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            f()
        samples.append((time.perf_counter() - start) / number)
    return sorted(samples)[len(samples) // 2]


def main():
    import bicycleparameters as bp
    from bicycleparameters.bicycle import benchmark_par_to_canonical

    data = os.path.join(os.path.dirname(bp.__file__), "app-data")
    theirs = bp.Bicycle("Benchmark", pathToData=data)
    ours = whipple.Bicycle.from_bicycleparameters(theirs)
    speeds = np.linspace(0.0, 10.0, 1001)

    bp_eig = median_seconds(lambda: theirs.eig(speeds), repeat=5)
    our_eig = median_seconds(lambda: ours.eigenvalues(speeds), repeat=15)
    print(f"eigenvalue sweep, 1001 speeds: BicycleParameters eig {bp_eig * 1e3:.2f} ms, "
          f"whipple {our_eig * 1e3:.3f} ms: {bp_eig / our_eig:.0f}x faster (target >= 50x)")

    par = {k: v for k, v in ours.parameters.items()}
    bp_can = median_seconds(lambda: benchmark_par_to_canonical(par), number=2000)
    our_can = median_seconds(lambda: ours.canonical(), number=20000)
    print(f"canonical(): BicycleParameters benchmark_par_to_canonical {bp_can * 1e6:.2f} us, "
          f"whipple {our_can * 1e6:.3f} us: {bp_can / our_can:.0f}x faster (target >= 20x)")

    rng = np.random.default_rng(0)
    base = np.array(list(ours.parameters.values()))
    rows = base * rng.uniform(0.9, 1.1, size=(1_000_000, 26))
    many = median_seconds(lambda: whipple.canonical_many(rows, validate=False), repeat=5)
    print(f"canonical_many, 10^6 bicycles: {many:.3f} s (target <= 1 s; "
          f"{os.cpu_count()} cores), numpy in and out, validate=False")
    # The checked path, on rows that obey the rules (the frames' inertia
    # varied together, so the triangle inequalities hold).
    valid = base * rng.uniform(0.9, 1.1, size=(1_000_000, 1))
    checked = median_seconds(lambda: whipple.canonical_many(valid), repeat=5)
    print(f"canonical_many, 10^6 bicycles, validated: {checked:.3f} s")
    speeds_many = median_seconds(
        lambda: whipple.critical_speeds_many(rows[:100_000], validate=False), repeat=3)
    print(f"critical_speeds_many, 10^5 bicycles: {speeds_many:.3f} s")

    turns(ours)


def turns(bike):
    """A steady turn (5 m/s, 0.2 rad) by Bicycle.steady_turn, beside
    scipy's fsolve on the same derived equations (the steer and steer
    torque that zero the accelerations of Bicycle.state_rate, the pitch by
    Bicycle.pitch), started at the linear equations' answer; and the
    hands-free turns at one speed."""
    from scipy.optimize import fsolve

    v, phi = 5.0, 0.2
    turn = bike.steady_turn(v, phi)

    def residual(x):
        delta, torque = x
        state = bike.upright(v)
        state[3], state[5] = phi, delta
        state[4] = bike.pitch(phi, delta)
        rate = bike.state_rate(state, [0.0, torque, 0.0])
        return [rate[8], rate[9]]

    _, _, k0, k2 = bike.canonical()
    k = bike.parameters["g"] * k0 + v * v * k2
    start = [-k[0, 0] * phi / k[0, 1], 0.0]
    start[1] = k[1, 0] * phi + k[1, 1] * start[0]

    def solve():
        return fsolve(residual, start, xtol=1e-12)

    ours = median_seconds(lambda: bike.steady_turn(v, phi), number=2000)
    theirs = median_seconds(solve, number=200)
    delta, _ = solve()
    assert abs(delta - turn["steer"]) < 1e-9, (delta, turn["steer"])
    print(f"steady turn (5 m/s, 0.2 rad) with eigenvalues: whipple {ours * 1e6:.1f} us, "
          f"scipy fsolve on the same equations (no eigenvalues) {theirs * 1e6:.0f} us: "
          f"{theirs / ours:.0f}x faster")
    free = median_seconds(lambda: bike.hands_free_turns(speed=5.0), number=50)
    print(f"hands-free turns at 5 m/s: whipple {free * 1e3:.2f} ms (target <= 1 ms), "
          f"{len(bike.hands_free_turns(speed=5.0))} found")


if __name__ == "__main__":
    main()
