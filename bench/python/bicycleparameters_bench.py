"""What whipple's users would otherwise run: BicycleParameters'
benchmark_par_to_canonical (Appendix A typed in by hand) and its eigenvalue
sweep (state matrix + numpy.linalg.eig per speed). Prints JSON with the
seconds per call, for the regenerate benchmark to compare against."""

import json
import time

import numpy as np
from bicycleparameters.bicycle import ab_matrix, benchmark_par_to_canonical

par = {"IBxx": 9.2, "IBxz": 2.4, "IByy": 11.0, "IBzz": 2.8, "IFxx": 0.1405, "IFyy": 0.28,
       "IHxx": 0.05892, "IHxz": -0.00756, "IHyy": 0.06, "IHzz": 0.00708, "IRxx": 0.0603,
       "IRyy": 0.12, "c": 0.08, "g": 9.81, "lam": np.pi / 10.0, "mB": 85.0, "mF": 3.0,
       "mH": 4.0, "mR": 2.0, "rF": 0.35, "rR": 0.3, "v": 5.0, "w": 1.02, "xB": 0.3,
       "xH": 0.9, "zB": -0.9, "zH": -0.7}


def median_seconds(f, n):
    samples = []
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(n):
            f()
        samples.append((time.perf_counter() - start) / n)
    return sorted(samples)[len(samples) // 2]


canonical = median_seconds(lambda: benchmark_par_to_canonical(par), 2000)
M, C1, K0, K2 = benchmark_par_to_canonical(par)
speeds = np.linspace(0.0, 10.0, 101)


def sweep():
    for v in speeds:
        A, _ = ab_matrix(M, C1, K0, K2, v, par["g"])
        np.linalg.eig(A)


eig = median_seconds(sweep, 50) / len(speeds)
print(json.dumps({"canonical_s": canonical, "eigenvalues_per_speed_s": eig}))
