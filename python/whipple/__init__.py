"""The Whipple bicycle from derived, proven closed forms.

The linearized equations of motion of Meijaard, Papadopoulos, Ruina &
Schwab (2007), ``M q'' + v C1 q' + (g K0 + v^2 K2) q = f``, and the full
nonlinear equations, derived symbolically by whipple's ``derive`` tool and
proven equal to the paper's Appendix A; the analysis is the Rust crate
``whipple``'s, these are thin bindings.

>>> import whipple
>>> bike = whipple.Bicycle.benchmark()
>>> round(bike.weave_speed, 6)
4.292383
"""

from ._whipple import (
    PARAMETER_NAMES,
    RIDER_LEAN_STATE_FIELDS,
    STATE_FIELDS,
    Bicycle,
    ClosedLoop,
    LinearModel,
    RiderLean,
    __version__,
    canonical_many,
    critical_speeds_many,
    eigenvalues_many,
)
from ._plot import plot_simulation

__all__ = [
    "Bicycle",
    "ClosedLoop",
    "LinearModel",
    "PARAMETER_NAMES",
    "RIDER_LEAN_STATE_FIELDS",
    "RiderLean",
    "STATE_FIELDS",
    "__version__",
    "canonical_many",
    "critical_speeds_many",
    "eigenvalues_many",
    "plot_simulation",
]
