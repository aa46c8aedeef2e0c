"""The command's figures on matplotlib axes: Figure 3 of Meijaard et al.
(2007), the nonlinear run's Figure 4, Bode diagrams and tornado charts.
Each helper draws on the axes it is given (new ones otherwise) and returns
them."""

from __future__ import annotations

import numpy as np


def _pyplot(what):
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the install
        raise ImportError(f"{what} needs matplotlib: pip install 'whipple[plot]'") from e
    return plt


def _mark_speeds(ax, marks):
    """Vertical dotted lines at the speeds `marks` ((label, v) pairs), the
    labels at the top, staggered downwards where they would overprint."""
    placed = []
    lo, hi = ax.get_xlim()
    for label, v in sorted(marks, key=lambda m: m[1]):
        ax.axvline(v, color="0.4", linestyle=":", linewidth=1)
        # Labels closer than 6 % of the axis stagger.
        row = sum(1 for u in placed if abs(u - v) < 0.06 * (hi - lo))
        placed.append(v)
        ax.annotate(label, (v, 1.0), xycoords=("data", "axes fraction"),
                    xytext=(2, -12 - 12 * row), textcoords="offset points")


def plot_eigenvalues(bicycle, speeds=None, ax=None, ylim=None):
    """Real parts (solid) and imaginary parts (dashed) of the eigenvalues
    against forward speed, coloured by mode, the self-stable range shaded,
    every v_w, v_c and v_d marked (as `whipple analyze --plot` draws it);
    the legend beside the axes, off the data. `ylim=(-10, 10)` gives the
    paper's range. Returns the axis."""
    plt = _pyplot("plot_eigenvalues")
    if speeds is None:
        speeds = np.linspace(0.0, 10.0, 401)
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size < 2:
        raise ValueError("speeds: expected a 1-D array of at least two speeds")
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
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
            mask = modes[:, k] == mode
            if not mask.any():
                continue
            re = np.where(mask, eig[:, k].real, np.nan)
            im = np.where(mask & (eig[:, k].imag > 0), eig[:, k].imag, np.nan)
            label = mode if mode not in labelled else None
            labelled.add(mode)
            ax.plot(speeds, re, "-", color=colours[mode], label=label)
            if np.isfinite(im).any():
                ax.plot(speeds, im, "--", color=colours[mode])
    v_lo, v_hi = float(speeds.min()), float(speeds.max())
    for lo, hi in bicycle.stable_speeds(v_hi):
        ax.axvspan(max(lo, v_lo), hi, color="0.9", zorder=0, label="self-stable" if "stable" not in labelled else None)
        labelled.add("stable")
    ax.set_xlim(v_lo, v_hi)
    marks = [("$v_w$", bicycle.weave_speed), ("$v_c$", bicycle.capsize_speed)]
    marks += [("$v_d$", v) for v, _, kind in bicycle.double_roots() if kind == "merge"]
    _mark_speeds(ax, [(n, v) for n, v in marks if v is not None and v_lo <= v <= v_hi])
    ax.axhline(0.0, color="black", linewidth=0.6)
    if ylim is not None:
        ax.set_ylim(*ylim)
    else:
        finite = np.isfinite(eig.real)
        low = max(-10.0, float(np.min(eig.real[finite]))) if finite.any() else -10.0
        ax.set_ylim(low, 10.0)
    ax.set_xlabel("forward speed $v$ [m/s]")
    ax.set_ylabel("eigenvalue [1/s]: real (solid), imaginary (dashed)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return ax


def plot_simulation(run, ax=None, title=None):
    """Figure 4 of Meijaard et al. (2007) for a run of `Bicycle.simulate`:
    the lean rate and the steer rate (left axis, rad/s) and the forward
    speed (right axis, m/s) against time, as `whipple simulate --plot`
    draws it. Returns (left axis, right axis)."""
    plt = _pyplot("plot_simulation")
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    t = np.asarray(run["t"])
    state = np.asarray(run["state"])
    fields = ("phi_dot", "delta_dot")
    from . import RIDER_LEAN_STATE_FIELDS, STATE_FIELDS
    names = STATE_FIELDS if state.shape[1] == len(STATE_FIELDS) else RIDER_LEAN_STATE_FIELDS
    lean, steer = (state[:, list(names).index(f)] for f in fields)
    ax.plot(t, lean, color="tab:blue", label="lean rate $\\dot\\phi$")
    ax.plot(t, steer, color="tab:red", label="steer rate $\\dot\\delta$")
    ax.set_xlabel("time $t$ [s]")
    ax.set_ylabel("rate [rad/s]")
    right = ax.twinx()
    right.plot(t, run["v"], color="black", label="forward speed $v$")
    right.set_ylabel("forward speed $v$ [m/s]")
    lines = ax.get_lines() + right.get_lines()
    ax.legend(lines, [line.get_label() for line in lines], loc="upper left",
              bbox_to_anchor=(1.1, 1.0), borderaxespad=0.0)
    ax.set_xlim(float(t.min()), float(t.max()) if t.size > 1 else 1.0)
    if run.get("ending") not in (None, "completed"):
        ax.set_title(title or f"{run['ending']} at t = {run['ended_at']:.3f} s")
    elif title:
        ax.set_title(title)
    return ax, right


def plot_bode(bicycle, input, output, v, omegas=None, axes=None):
    """The Bode diagram of the transfer function from `input` ("lean" or
    "steer" torque) to `output` ("lean" or "steer" angle) at speed `v`:
    magnitude (dB) above, phase (degrees, unwrapped) below, against ω on a
    log axis, as `whipple bode` draws it. Returns (magnitude axis, phase
    axis)."""
    plt = _pyplot("plot_bode")
    if omegas is None:
        omegas = np.logspace(-1, 2, 400)
    omegas = np.asarray(omegas, dtype=float)
    if omegas.ndim != 1 or omegas.size < 2 or (omegas <= 0).any():
        raise ValueError("omegas: expected a 1-D array of at least two frequencies > 0 (rad/s)")
    if axes is None:
        _, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5), layout="constrained")
    magnitude, phase = axes
    r = bicycle.frequency_response(input, output, v, omegas)
    magnitude.semilogx(r["omega"], r["magnitude_db"], color="tab:blue")
    phase.semilogx(r["omega"], r["phase_deg"], color="tab:blue")
    magnitude.set_ylabel("magnitude [dB]")
    phase.set_ylabel("phase [deg]")
    phase.set_xlabel("frequency $\\omega$ [rad/s]")
    magnitude.set_title(f"{input} torque to {output} angle at v = {v:g} m/s")
    for a in axes:
        a.grid(True, which="both", color="0.9")
    return magnitude, phase


def plot_tornado(bicycle, ax=None):
    """The tornado chart of `whipple sensitivity --plot`: the change of the
    weave and capsize speeds (m/s) that a +1 % change of each parameter
    makes, from the exact gradients, one row per parameter with an effect,
    the largest at the top. Returns the axis."""
    plt = _pyplot("plot_tornado")
    gradients = bicycle.speed_gradients()
    p = bicycle.parameters
    rows = []
    for name in p:
        w = gradients["weave"][name] * 0.01 * p[name] if gradients["weave"] else None
        c = gradients["capsize"][name] * 0.01 * p[name] if gradients["capsize"] else None
        largest = max(abs(x) for x in (w, c) if x is not None) if (w, c) != (None, None) else 0.0
        if largest > 0.0:
            rows.append((largest, name, w, c))
    if not rows:
        raise ValueError("plot_tornado: neither speed has a derivative: nothing to draw")
    rows.sort(key=lambda r: -r[0])
    if ax is None:
        _, ax = plt.subplots(figsize=(7, 1.2 + 0.3 * len(rows)), layout="constrained")
    y = np.arange(len(rows))[::-1]
    h = 0.38
    for k, (label, colour) in enumerate((("$\\Delta v_w$", "#1f5fbf"), ("$\\Delta v_c$", "#c0392b"))):
        values = [r[2 + k] if r[2 + k] is not None else np.nan for r in rows]
        ax.barh(y + (h / 2 if k == 0 else -h / 2), values, height=h, color=colour, label=label)
    ax.set_yticks(y, [r[1] for r in rows])
    ax.axvline(0.0, color="black", linewidth=0.6)
    half = 1.05 * max(r[0] for r in rows)
    ax.set_xlim(-half, half)
    ax.set_xlabel("change for a +1 % change of the parameter [m/s]")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return ax


def plot_handling(bicycle, speeds=(3.0, 5.0, 7.0), max_lean=0.6, points=40, ax=None):
    """The handling diagram of `whipple turn --plot`: the steer torque of
    steady turns against their lateral acceleration, one curve per speed,
    stable turns solid and unstable dashed; a sweep that stops short (its
    branch folds or ends) says where in the legend. Returns the axis."""
    plt = _pyplot("plot_handling")
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, curve in enumerate(bicycle.handling(list(speeds), max_lean, points)):
        colour = colours[k % len(colours)]
        a, t = curve["lateral_acceleration"], curve["steer_torque"]
        stable = np.asarray(curve["stable"], dtype=bool)
        # The dashed part reaches the last stable turn, so the curve is
        # unbroken where the stability changes.
        dashed = ~stable
        dashed[1:] |= ~stable[:-1]
        dashed[:-1] |= ~stable[1:]
        label = f"v = {curve['speed']:g} m/s" + (" (ends early)" if curve["end"] else "")
        ax.plot(a, np.where(stable, t, np.nan), "-", color=colour, label=label)
        ax.plot(a, np.where(dashed, t, np.nan), "--", color=colour)
    ax.axhline(0.0, color="black", linewidth=0.6)
    ax.set_xlabel("lateral acceleration $v \\dot\\psi$ [m/s$^2$]")
    ax.set_ylabel("steer torque $T_\\delta$ [N m]")
    ax.set_title("steady turns: stable solid, unstable dashed")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    return ax


def plot_hands_free(bicycle, leans=None, ax=None):
    """The hands-free steady turns (T_delta = 0) against speed, in the
    manner of Basu-Mandal, Chatterjee and Papadopoulos (2007), as
    `whipple turn --hands-free --plot`: lean and steer against speed, each
    turn at the leans asked (default 0.05-1.2 rad), stable ones filled,
    unstable open. Returns the axis."""
    plt = _pyplot("plot_hands_free")
    if leans is None:
        leans = np.linspace(0.05, 1.2, 24)
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    for key, colour, name in (("lean", "tab:blue", "lean $\\phi$"), ("steer", "tab:red", "steer $\\delta$")):
        for stable, fill in ((True, colour), (False, "none")):
            v, y = [], []
            for phi in leans:
                for t in bicycle.hands_free_turns(lean=float(phi)):
                    if t["stable"] == stable:
                        v.append(t["speed"])
                        y.append(t[key])
            label = f"{name}, {'stable' if stable else 'unstable'}"
            ax.plot(v, y, "o", markerfacecolor=fill, markeredgecolor=colour, linestyle="none",
                    label=label if v else None)
    ax.set_xlabel("forward speed $v$ [m/s]")
    ax.set_ylabel("angle [rad]")
    ax.set_title("hands-free steady turns ($T_\\delta$ = 0)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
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
    plt = _pyplot("plot_eigenvalues")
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
