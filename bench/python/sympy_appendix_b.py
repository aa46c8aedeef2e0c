"""The Appendix-B derivation that whipple's derive performs, done with SymPy:
the anchor of the regeneration benchmark (BENCHMARKS.md).

Same steps: the intermediate quantities (A.1)-(A.19), the balances
(B.1)-(B.3), (B.6)-(B.7) obtained from (B.4)-(B.5) by differentiating,
subtracting and solving, F_Fy eliminated, the 16 entries collected,
simplified, and printed as C and LaTeX. Prints the wall time."""

import sys
import time

import sympy as sp

start = time.perf_counter()
t = sp.Symbol("t")
(w, c, lam, g, rR, mR, IRxx, IRyy, xB, zB, mB, IBxx, IByy, IBzz, IBxz,
 xH, zH, mH, IHxx, IHyy, IHzz, IHxz, rF, mF, IFxx, IFyy, v) = sp.symbols(
    "w c lambda g r_R m_R I_Rxx I_Ryy x_B z_B m_B I_Bxx I_Byy I_Bzz I_Bxz "
    "x_H z_H m_H I_Hxx I_Hyy I_Hzz I_Hxz r_F m_F I_Fxx I_Fyy v")
phi, delta, psi, yP = (sp.Function(n)(t) for n in ("phi", "delta", "psi", "y_P"))
FFy, TB, TH = sp.symbols("F_Fy T_phi T_delta")

# Appendix A, (A.1)-(A.19).
mT = mR + mB + mH + mF
xT = (xB * mB + xH * mH + w * mF) / mT
zT = (-rR * mR + zB * mB + zH * mH - rF * mF) / mT
ITxx = IRxx + IBxx + IHxx + IFxx + mR * rR**2 + mB * zB**2 + mH * zH**2 + mF * rF**2
ITxz = IBxz + IHxz - mB * xB * zB - mH * xH * zH + mF * w * rF
IRzz, IFzz = IRxx, IFxx
ITzz = IRzz + IBzz + IHzz + IFzz + mB * xB**2 + mH * xH**2 + mF * w**2
mA = mH + mF
xA = (xH * mH + w * mF) / mA
zA = (zH * mH - rF * mF) / mA
IAxx = IHxx + IFxx + mH * (zH - zA)**2 + mF * (rF + zA)**2
IAxz = IHxz - mH * (xH - xA) * (zH - zA) + mF * (w - xA) * (rF + zA)
IAzz = IHzz + IFzz + mH * (xH - xA)**2 + mF * (w - xA)**2
uA = (xA - w - c) * sp.cos(lam) - zA * sp.sin(lam)
IAll = mA * uA**2 + IAxx * sp.sin(lam)**2 + 2 * IAxz * sp.sin(lam) * sp.cos(lam) + IAzz * sp.cos(lam)**2
IAlx = -mA * uA * zA + IAxx * sp.sin(lam) + IAxz * sp.cos(lam)
IAlz = mA * uA * xA + IAxz * sp.sin(lam) + IAzz * sp.cos(lam)
mu = c / w * sp.cos(lam)
SR, SF = IRyy / rR, IFyy / rF
ST = SR + SF
SA = mA * uA + mu * mT * xT

d = sp.diff
# (B.1)-(B.3)
lean = (-mT * d(yP, t, 2) * zT + ITxx * d(phi, t, 2) + ITxz * d(psi, t, 2) + IAlx * d(delta, t, 2)
        + d(psi, t) * v * ST + d(delta, t) * v * SF * sp.cos(lam)
        - (TB - g * mT * zT * phi + g * SA * delta))
yaw = (mT * d(yP, t, 2) * xT + ITxz * d(phi, t, 2) + ITzz * d(psi, t, 2) + IAlz * d(delta, t, 2)
       - d(phi, t) * v * ST - d(delta, t) * v * SF * sp.sin(lam) - w * FFy)
steer = (mA * d(yP, t, 2) * uA + IAlx * d(phi, t, 2) + IAlz * d(psi, t, 2) + IAll * d(delta, t, 2)
         + v * SF * (-d(phi, t) * sp.cos(lam) + d(psi, t) * sp.sin(lam))
         - (TH - c * FFy * sp.cos(lam) + g * (phi + delta * sp.sin(lam)) * SA))
# (B.4)-(B.5); (B.6)-(B.7) derived.
rear = d(yP, t) - v * psi
front = d(yP + w * psi - c * delta * sp.cos(lam), t) - v * (psi + delta * sp.cos(lam))
psi_d = sp.solve(sp.expand(front - rear), d(psi, t))[0]
psi_dd = d(psi_d, t)
yP_dd = sp.solve(d(rear, t).subs(d(psi, t), psi_d), d(yP, t, 2))[0]
subs = {d(psi, t, 2): psi_dd, d(yP, t, 2): yP_dd, d(psi, t): psi_d}
F = sp.solve(yaw, FFy)[0]
eqs = [sp.expand(lean.subs(subs)), sp.expand(steer.subs(FFy, F).subs(subs))]

keys = {"M": [d(phi, t, 2), d(delta, t, 2)], "C1": [v * d(phi, t), v * d(delta, t)],
        "K0": [g * phi, g * delta], "K2": [v**2 * phi, v**2 * delta]}
out = []
for name, (kp, kd) in keys.items():
    for row, eq in enumerate(eqs):
        for col, key in enumerate((kp, kd)):
            dummy = sp.Symbol("k")
            entry = sp.expand(eq.subs(key, dummy)).coeff(dummy)
            entry = sp.simplify(entry)
            out.append((f"{name}_{row}{col}", sp.ccode(entry), sp.latex(entry)))
elapsed = time.perf_counter() - start
for name, code, tex in out:
    assert code and tex, name
print(f"sympy {sp.__version__}: Appendix-B derivation, simplification and C/LaTeX printing "
      f"of 16 entries in {elapsed:.2f} s", file=sys.stderr)
print(f"{elapsed:.6f}")
