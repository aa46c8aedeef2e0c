#!/usr/bin/env python3
"""A high-precision reference for whipple's stability analysis.

Draws random valid bicycles over wide ranges (its own generator: toy and
giant scales, masses from 1e-3 to 1e3 kg, negative trail, steer axes near
0 and near ±π/2, wheels with I_yy = 2 I_xx, massless forks, no gyroscopic
effect) and computes, in 50-digit arithmetic with mpmath, from Appendix A
transcribed here a third time (from ../shared/spec, independently of the
Rust code and of tests/src/appendix_a.rs):

* the capsize speed, from a0(v) = 0;
* every weave speed: positive roots of the Hurwitz determinant at which
  a complex pair lies on the imaginary axis;
* every double root: positive roots of the discriminant in s where the
  number of real eigenvalues changes as v increases, with s there and
  which way it changes ("merge": two real roots become a complex pair,
  the paper's v_d; "split": a pair becomes two real roots);
* the self-stable speed ranges on (0, ∞);
* the eigenvalues at a few speeds;
* every closed form whipple-generated emits (the entries of M, C1, K0, K2,
  the coefficients of (6.5), v_c² and the inertia of (5.2)), each with its
  sensitivity to the parameters, for the audit of their floating-point
  accuracy.

Coefficients that vanish identically (a02 without gyroscopic effect, for
one) come out as rounding residue even at 50 digits; every coefficient is
computed beside the sum of the magnitudes of its terms and set to 0 when
it is below 1e-40 of that.

    python3 tests/reference/reference.py > tests/reference/random-bicycles.json

needs mpmath (pip install mpmath) and takes a few minutes. The output is
committed; tests/tests/reference.rs compares the Rust analysis with it.
"""

import json
import math
import random
import sys

import mpmath as mp

mp.mp.dps = 50
ZERO_RELATIVE = mp.mpf("1e-40")
SEED = 20261212
COUNT = 2000
SPEEDS = [0.0, 1.0, 5.0, 20.0]

CATEGORIES = [
    "typical",
    "toy (x0.1)",
    "giant (x10)",
    "masses 1e-3 to 1e3 kg",
    "negative trail",
    "steer axis near 0",
    "steer axis near ±π/2",
    "wheels with I_yy = 2 I_xx",
    "massless fork",
    "no gyroscopic effect",
]


def frame_inertia(rng, scale):
    """(I_xx, I_yy, I_zz, I_xz) of a body symmetric about x–z: principal
    moments a, b in the plane rotated by a random angle, I_yy obeying the
    triangle inequality."""
    a = scale * rng.uniform(0.05, 1.0)
    b = scale * rng.uniform(0.05, 1.0)
    yy = rng.uniform(abs(a - b), a + b)
    t = rng.uniform(-1.5, 1.5)
    s, c = math.sin(t), math.cos(t)
    return (a * c * c + b * s * s, yy, a * s * s + b * c * c, (a - b) * s * c)


def bicycle(rng, category):
    w = rng.uniform(0.6, 1.6)
    p = {
        "w": w,
        "c": rng.uniform(0.0, 0.25),
        "lam": rng.uniform(-0.2, 0.6),
        "g": rng.uniform(9.0, 10.0),
        "rR": rng.uniform(0.15, 0.5),
        "rF": rng.uniform(0.15, 0.5),
        "mR": rng.uniform(0.5, 6.0),
        "mF": rng.uniform(0.5, 6.0),
        "xB": rng.uniform(-0.1 * w, 0.8 * w),
        "zB": -rng.uniform(0.3, 1.4),
        "mB": rng.uniform(10.0, 120.0),
        "xH": rng.uniform(0.6 * w, 1.15 * w),
        "zH": -rng.uniform(0.3, 1.2),
        "mH": rng.uniform(0.5, 10.0),
    }
    if category == 3:
        for m in ["mR", "mF", "mB", "mH"]:
            p[m] = 10.0 ** rng.uniform(-3.0, 3.0)
    p["IBxx"], p["IByy"], p["IBzz"], p["IBxz"] = frame_inertia(rng, 0.15 * p["mB"])
    p["IHxx"], p["IHyy"], p["IHzz"], p["IHxz"] = frame_inertia(rng, 0.08 * p["mH"])
    for wheel in "RF":
        m, r = p["m" + wheel], p["r" + wheel]
        xx = m * r * r * rng.uniform(0.2, 0.55)
        p["I%sxx" % wheel] = xx
        p["I%syy" % wheel] = 2.0 * xx if category == 7 else xx * rng.uniform(1.0, 2.0)
    if category == 4:
        p["c"] = -rng.uniform(0.005, 0.3)
        p["lam"] = rng.uniform(-0.6, 0.6)
    elif category == 5:
        p["lam"] = rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-9.0, -2.0)
    elif category == 6:
        p["lam"] = rng.choice([-1.0, 1.0]) * (math.pi / 2 - 10.0 ** rng.uniform(-6.0, -1.0))
    elif category == 8:
        p["mH"] = 0.0
        p["IHxx"] = p["IHyy"] = p["IHzz"] = p["IHxz"] = 0.0
    elif category == 9:
        p["IRyy"] = p["IFyy"] = 0.0
    if category in (1, 2):
        k = 0.1 if category == 1 else 10.0
        for name in p:
            if name in ("lam", "g"):
                continue
            if name.startswith("m"):
                p[name] *= k**3
            elif name.startswith("I"):
                p[name] *= k**5
            else:
                p[name] *= k
    return p


def appendix_a(p):
    """M, C1, K0, K2 (each [[φφ, φδ], [δφ, δδ]]), as Appendix A gives them."""
    q = {k: mp.mpf(v) for k, v in p.items()}
    w, c, lam = q["w"], q["c"], q["lam"]
    sl, cl = mp.sin(lam), mp.cos(lam)
    mR, mB, mH, mF = q["mR"], q["mB"], q["mH"], q["mF"]
    rR, rF = q["rR"], q["rF"]
    xB, zB, xH, zH = q["xB"], q["zB"], q["xH"], q["zH"]
    mT = mR + mB + mH + mF
    xT = (xB * mB + xH * mH + w * mF) / mT
    zT = (-rR * mR + zB * mB + zH * mH - rF * mF) / mT
    ITxx = q["IRxx"] + q["IBxx"] + q["IHxx"] + q["IFxx"] + mR * rR**2 + mB * zB**2 + mH * zH**2 + mF * rF**2
    ITxz = q["IBxz"] + q["IHxz"] - mB * xB * zB - mH * xH * zH + mF * w * rF
    IRzz, IFzz = q["IRxx"], q["IFxx"]
    ITzz = IRzz + q["IBzz"] + q["IHzz"] + IFzz + mB * xB**2 + mH * xH**2 + mF * w**2
    mA = mH + mF
    xA = (xH * mH + w * mF) / mA
    zA = (zH * mH - rF * mF) / mA
    IAxx = q["IHxx"] + q["IFxx"] + mH * (zH - zA) ** 2 + mF * (rF + zA) ** 2
    IAxz = q["IHxz"] - mH * (xH - xA) * (zH - zA) + mF * (w - xA) * (rF + zA)
    IAzz = q["IHzz"] + IFzz + mH * (xH - xA) ** 2 + mF * (w - xA) ** 2
    uA = (xA - w - c) * cl - zA * sl
    IAll = mA * uA**2 + IAxx * sl**2 + 2 * IAxz * sl * cl + IAzz * cl**2
    IAlx = -mA * uA * zA + IAxx * sl + IAxz * cl
    IAlz = mA * uA * xA + IAxz * sl + IAzz * cl
    mu = c / w * cl
    SR, SF = q["IRyy"] / rR, q["IFyy"] / rF
    ST = SR + SF
    SA = mA * uA + mu * mT * xT
    M = [[ITxx, IAlx + mu * ITxz], [IAlx + mu * ITxz, IAll + 2 * mu * IAlz + mu**2 * ITzz]]
    K0 = [[mT * zT, -SA], [-SA, -SA * sl]]
    K2 = [[mp.mpf(0), (ST - mT * zT) * cl / w], [mp.mpf(0), (SA + SF * sl) * cl / w]]
    C1 = [
        [mp.mpf(0), mu * ST + SF * cl + ITxz / w * cl - mu * mT * zT],
        [-(mu * ST + SF * cl), IAlz / w * cl + mu * (SA + ITzz / w * cl)],
    ]
    return M, C1, K0, K2, q["g"]


class Poly:
    """A polynomial in one variable (ascending coefficients), each with the
    sum of the magnitudes of the terms that made it."""

    def __init__(self, c, mag=None):
        self.c = list(c)
        self.mag = list(mag) if mag is not None else [abs(x) for x in c]

    def __add__(self, o):
        n = max(len(self.c), len(o.c))
        get = lambda l, i: l[i] if i < len(l) else mp.mpf(0)
        return Poly([get(self.c, i) + get(o.c, i) for i in range(n)],
                    [get(self.mag, i) + get(o.mag, i) for i in range(n)])

    def __mul__(self, o):
        if not isinstance(o, Poly):
            o = Poly([mp.mpf(o)])
        c = [mp.mpf(0)] * (len(self.c) + len(o.c) - 1)
        m = [mp.mpf(0)] * len(c)
        for i, (a, am) in enumerate(zip(self.c, self.mag)):
            for j, (b, bm) in enumerate(zip(o.c, o.mag)):
                c[i + j] += a * b
                m[i + j] += am * bm
        return Poly(c, m)

    def cleaned(self):
        """Coefficients that are rounding residue set to 0, trailing zeros
        dropped."""
        c = [x if abs(x) > ZERO_RELATIVE * m else mp.mpf(0) for x, m in zip(self.c, self.mag)]
        while c and c[-1] == 0:
            c.pop()
        return c


def characteristic(p):
    """a_k(v) for k = 0..4, as Poly in v: det(M s² + v C1 s + g K0 + v² K2)."""
    M, C1, K0, K2, g = appendix_a(p)
    # Each element as a polynomial in s whose coefficients are Poly in v.
    def element(i, j):
        return {0: Poly([g * K0[i][j], 0, K2[i][j]]), 1: Poly([0, C1[i][j]]), 2: Poly([M[i][j]])}

    def mul(x, y):
        out = {}
        for a, pa in x.items():
            for b, pb in y.items():
                out[a + b] = out[a + b] + pa * pb if a + b in out else pa * pb
        return out

    d1 = mul(element(0, 0), element(1, 1))
    d2 = mul(element(0, 1), element(1, 0))
    return [d1[k] + d2[k] * -1 for k in range(5)]


def even_roots(poly):
    """Positive real v with poly(v) = 0, for an even polynomial in v."""
    c = poly.cleaned()
    if any(x != 0 for x in c[1::2]):
        raise ValueError("not even in v: %s" % c)
    sq = c[0::2]
    while sq and sq[-1] == 0:
        sq.pop()
    if len(sq) <= 1:
        return []
    roots = mp.polyroots(list(reversed(sq)), maxsteps=400, extraprec=200)
    out = []
    for r in roots:
        r = mp.mpc(r)
        if abs(r.imag) <= mp.mpf("1e-30") * max(1, abs(r)) and r.real > 0:
            out.append(mp.sqrt(r.real))
    return sorted(out)


def eigenvalues(a, v):
    coeffs = [a[k].cleaned() for k in range(5)]
    at = [mp.polyval(list(reversed(ck)), v) if ck else mp.mpf(0) for ck in coeffs]
    roots = mp.polyroots(list(reversed(at)), maxsteps=400, extraprec=200)
    roots = [mp.mpc(r) for r in roots]
    scale = max([mp.mpf(1)] + [abs(r) for r in roots])
    return [mp.mpc(r.real, 0) if abs(r.imag) <= mp.mpf("1e-30") * scale else r for r in roots]


def real_count(roots):
    return sum(1 for r in roots if r.imag == 0)


def hurwitz(a):
    a0, a1, a2, a3, a4 = a
    return a3 * a2 * a1 + (a4 * a1 * a1) * -1 + (a3 * a3 * a0) * -1


def discriminant(a):
    e, d, c, b, aa = a
    terms = [
        (256, [aa, aa, aa, e, e, e]), (-192, [aa, aa, b, d, e, e]), (-128, [aa, aa, c, c, e, e]),
        (144, [aa, aa, c, d, d, e]), (-27, [aa, aa, d, d, d, d]), (144, [aa, b, b, c, e, e]),
        (-6, [aa, b, b, d, d, e]), (-80, [aa, b, c, c, d, e]), (18, [aa, b, c, d, d, d]),
        (16, [aa, c, c, c, c, e]), (-4, [aa, c, c, c, d, d]), (-27, [b, b, b, b, e, e]),
        (18, [b, b, b, c, d, e]), (-4, [b, b, b, d, d, d]), (-4, [b, b, c, c, c, e]),
        (1, [b, b, c, c, d, d]),
    ]
    total = Poly([mp.mpf(0)])
    for k, fs in terms:
        t = Poly([mp.mpf(k)])
        for f in fs:
            t = t * f
        total = total + t
    return total


def stable(a, v):
    return all(r.real < 0 for r in eigenvalues(a, v))


COEFFICIENTS = [(4, 0), (3, 1), (2, 0), (2, 2), (1, 1), (1, 3), (0, 0), (0, 2)]


def emitted(p):
    """What whipple-generated emits, at 50 digits, as one list: the 16
    entries (M, C1, K0, K2, row-major), the a_kj of COEFFICIENTS, v_c²
    (None where a02 = 0) and the inertia of (5.2)."""
    M, C1, K0, K2, g = appendix_a(p)
    out = [x for m in (M, C1, K0, K2) for row in m for x in row]
    a = [Poly(ak.cleaned() or [mp.mpf(0)]) for ak in characteristic(p)]
    coefficient = lambda k, j: a[k].c[j] if j < len(a[k].c) else mp.mpf(0)
    out += [coefficient(k, j) for k, j in COEFFICIENTS]
    a02 = coefficient(0, 2)
    out.append(None if a02 == 0 else -coefficient(0, 0) / a02)
    q = {k: mp.mpf(v) for k, v in p.items()}
    mT = q["mR"] + q["mB"] + q["mH"] + q["mF"]
    out.append(q["rR"] ** 2 * mT + q["IRyy"] + (q["rR"] / q["rF"]) ** 2 * q["IFyy"])
    return out


def closed_forms(p):
    """Each emitted quantity with its first-order sensitivity to the
    parameters, Σᵢ |pᵢ ∂f/∂pᵢ| (central differences at 50 digits): the
    size of the change that rounding the parameters alone can make, the
    yardstick of a formula's floating-point error. A quantity that is small
    only because its terms cancel for this bicycle has a large sensitivity
    against its value; a formula that cancels where the quantity does not
    (the old v_c² without gyroscopic effect) shows an error far above it."""
    base = emitted(p)
    sensitivity = [mp.mpf(0)] * len(base)
    for name, value in p.items():
        if value == 0:
            continue
        h = abs(mp.mpf(value)) * mp.mpf("1e-20")
        up = emitted({**p, name: mp.mpf(value) + h})
        down = emitted({**p, name: mp.mpf(value) - h})
        for i, (u, d) in enumerate(zip(up, down)):
            if base[i] is not None and u is not None and d is not None:
                sensitivity[i] += abs(mp.mpf(value) * (u - d) / (2 * h))
    f = lambda x: None if x is None else float(x)
    pairs = [[f(x), f(s)] for x, s in zip(base, sensitivity)]
    return {
        "entries": pairs[:16],
        "characteristic": [[k, j] + pairs[16 + n] for n, (k, j) in enumerate(COEFFICIENTS)],
        "capsize_speed_squared": pairs[24],
        "forward_inertia": pairs[25],
    }


def analyse(p):
    a = characteristic(p)
    # Replace each a_k by its cleaned form (exact zeros where identically 0).
    a = [Poly(ak.cleaned() or [mp.mpf(0)]) for ak in a]
    a0 = a[0].c + [mp.mpf(0)] * 5
    capsize = None
    if a0[2] != 0 and -a0[0] / a0[2] > 0:
        capsize = mp.sqrt(-a0[0] / a0[2])

    weave = []
    crossings = even_roots(hurwitz(a))
    for v in crossings:
        # A weave speed where a complex pair lies on the imaginary axis (the
        # Hurwitz determinant also vanishes where two real roots are ±σ).
        roots = eigenvalues(a, v)
        scale = max([mp.mpf(1)] + [abs(z) for z in roots])
        if any(z.imag != 0 and abs(z.real) <= mp.mpf("1e-25") * scale for z in roots):
            weave.append(v)

    doubles = []
    candidates = even_roots(discriminant(a))
    for i, v in enumerate(candidates):
        gaps = [abs(v - u) / v for u in candidates if u != v] + [mp.mpf("1e-6") * 4]
        step = min(gaps) / 4
        below = real_count(eigenvalues(a, v * (1 - step)))
        above = real_count(eigenvalues(a, v * (1 + step)))
        if below != above:
            roots = eigenvalues(a, v)
            pair = min(
                ((x, y) for i1, x in enumerate(roots) for y in roots[i1 + 1:]),
                key=lambda xy: abs(xy[0] - xy[1]),
            )
            kind = "merge" if below > above else "split"
            doubles.append((v, ((pair[0] + pair[1]) / 2).real, kind))

    cuts = sorted(set([mp.mpf(0)] + ([capsize] if capsize else []) + crossings))
    ranges = []
    for lo, hi in zip(cuts, cuts[1:] + [mp.inf]):
        inside = (lo + hi) / 2 if hi != mp.inf else 2 * lo + 1
        if stable(a, inside):
            if ranges and ranges[-1][1] == lo:
                ranges[-1][1] = hi
            else:
                ranges.append([lo, hi])

    spectra = []
    for v in SPEEDS:
        roots = sorted(eigenvalues(a, mp.mpf(v)), key=lambda z: (z.real, z.imag))
        spectra.append({"v": v, "roots": [[float(z.real), float(z.imag)] for z in roots]})

    f = lambda x: float(x)
    return {
        "capsize_speed": f(capsize) if capsize else None,
        "weave_speeds": [f(v) for v in weave],
        "double_roots": [[f(v), f(s), kind] for v, s, kind in doubles],
        "stable_speeds": [[f(lo), None if hi == mp.inf else f(hi)] for lo, hi in ranges],
        "eigenvalues": spectra,
        "closed_forms": closed_forms(p),
    }


def main():
    rng = random.Random(SEED)
    count = int(sys.argv[1]) if len(sys.argv) > 1 else COUNT
    out = []
    for i in range(count):
        category = i % len(CATEGORIES)
        p = bicycle(rng, category)
        # Parameters as the exact decimal strings Python prints (they read back
        # to the same doubles with any correctly rounded parser).
        entry = {"category": CATEGORIES[category], "parameters": {k: repr(v) for k, v in p.items()}}
        entry.update(analyse(p))
        out.append(entry)
    json.dump(
        {
            "generated_by": "python3 tests/reference/reference.py (mpmath, 50 digits)",
            "seed": SEED,
            "bicycles": out,
        },
        sys.stdout,
        indent=None,
        separators=(",", ":"),
    )
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
