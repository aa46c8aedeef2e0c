"""Figure 3 of Meijaard et al. (2007) on a matplotlib axis."""

from __future__ import annotations

import numpy as np


def plot_eigenvalues(bicycle, speeds=None, ax=None):
    """Real parts (solid) and imaginary parts (dashed) of the eigenvalues
    against forward speed, coloured by mode, the self-stable range shaded,
    the weave and capsize speeds marked. Returns the axis."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the install
        raise ImportError(
            "plot_eigenvalues needs matplotlib: pip install 'whipple[plot]'"
        ) from e
    if speeds is None:
        speeds = np.linspace(0.0, 10.0, 401)
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size < 2:
        raise ValueError("speeds: expected a 1-D array of at least two speeds")
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4.5))
    eig = bicycle.eigenvalues(speeds)
    modes = bicycle.modes(speeds)
    colours = {
        "weave": "tab:blue",
        "capsize": "tab:red",
        "castering": "tab:green",
        "oscillatory": "tab:purple",
    }
    labelled = set()
    for k in range(4):
        for mode in colours:
            mask = np.array([m[k] == mode for m in modes])
            if not mask.any():
                continue
            re = np.where(mask, eig[:, k].real, np.nan)
            im = np.where(mask & (eig[:, k].imag > 0), eig[:, k].imag, np.nan)
            label = mode if mode not in labelled else None
            labelled.add(mode)
            ax.plot(speeds, re, "-", color=colours[mode], label=label)
            if np.isfinite(im).any():
                ax.plot(speeds, im, "--", color=colours[mode])
    for lo, hi in bicycle.stable_speeds(float(speeds.max())):
        ax.axvspan(lo, hi, color="0.9", zorder=0)
    for name, v in (("$v_w$", bicycle.weave_speed), ("$v_c$", bicycle.capsize_speed)):
        if v is not None and speeds.min() <= v <= speeds.max():
            ax.axvline(v, color="0.4", linestyle=":", linewidth=1)
            ax.annotate(name, (v, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(2, -12), textcoords="offset points")
    ax.axhline(0.0, color="black", linewidth=0.6)
    finite = np.isfinite(eig.real)
    low = max(-10.0, float(np.min(eig.real[finite]))) if finite.any() else -10.0
    ax.set_ylim(low, 10.0)
    ax.set_xlim(float(speeds.min()), float(speeds.max()))
    ax.set_xlabel("forward speed $v$ [m/s]")
    ax.set_ylabel("eigenvalue [1/s]: real (solid), imaginary (dashed)")
    ax.legend(loc="best")
    return ax


def _branches(eig):
    """The eigenvalues of each speed (rows) reordered so that each column
    follows one root continuously: each root takes the nearest of the next
    speed's that is still free."""
    out = np.array(eig, dtype=complex)
    for i in range(1, out.shape[0]):
        free = list(out[i])
        row = []
        for z in out[i - 1]:
            k = int(np.argmin([abs(w - z) for w in free]))
            row.append(free.pop(k))
        out[i] = row
    return out


def plot_model_eigenvalues(model, speeds=None, ax=None):
    """Figure 3 of a LinearModel of any order: real parts (solid) and
    positive imaginary parts (dashed) of its eigenvalues against speed,
    each root followed continuously in a colour of its own (the modes of a
    model of more than two degrees of freedom are not named), the stable
    ranges shaded and the speeds where eigenvalues cross the imaginary axis
    marked, as `whipple analyze --plot` draws it. Returns the axis."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the install
        raise ImportError(
            "plot_eigenvalues needs matplotlib: pip install 'whipple[plot]'"
        ) from e
    if speeds is None:
        speeds = np.linspace(0.0, 10.0, 401)
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size < 2:
        raise ValueError("speeds: expected a 1-D array of at least two speeds")
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 4.5))
    eig = _branches(model.eigenvalues(speeds))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k in range(eig.shape[1]):
        colour = colours[k % len(colours)]
        ax.plot(speeds, eig[:, k].real, "-", color=colour)
        im = np.where(eig[:, k].imag > 0, eig[:, k].imag, np.nan)
        if np.isfinite(im).any():
            ax.plot(speeds, im, "--", color=colour)
    v_max = float(speeds.max())
    for lo, hi in model.stable_speeds(v_max):
        ax.axvspan(max(lo, float(speeds.min())), hi, color="0.9", zorder=0)
    for v, _, _ in model.crossings(v_max):
        if speeds.min() <= v <= v_max:
            ax.axvline(v, color="0.4", linestyle=":", linewidth=1)
            ax.annotate(f"$v$ = {v:.3f}", (v, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(2, -12), textcoords="offset points")
    ax.axhline(0.0, color="black", linewidth=0.6)
    ax.set_xlim(float(speeds.min()), v_max)
    ax.set_xlabel("forward speed $v$ [m/s]")
    ax.set_ylabel("eigenvalue [1/s]: real (solid), imaginary (dashed)")
    ax.set_title("a colour per root; stable speeds shaded")
    return ax
