"""Re-derive the arm's equations of motion (Eqs. 14-17) with sympy and check them.

Independently of :mod:`mobile_pointer.dynamics`: the arm's centre of mass is
placed in the world from x(t), y(t), theta1..3(t) and the pivot height h; its
angular velocity comes from R = Rz(theta1 + theta2) Ry(-theta3) (positive
tilt raises the arm) with inertia diag(I2a, I2, I2) in the arm frame; the
turret adds 1/2 I1 psi_dot^2. Lagrange's equations are taken for theta2 and
theta3 only (x, y, theta1 prescribed), and only then is the rolling
constraint xdot = sdot cos(theta1), ydot = sdot sin(theta1) imposed, with its
derivative. The platform's energy cannot enter the arm equations (it does
not depend on theta2, theta3); it is kept only to compare K with Eq. 10.

Checks M_M, h_M against the closed forms of docs/derivations.md (D11-D13)
(symbolically), against ``hand_derived_terms`` at random states (to 1e-12)
and against imposing the constraint before differentiating (the paper's
route); lists the printed Eqs. 10, 16-17 (``paper_equations``) monomial by
monomial against the derivation and checks they differ by E7-E16 only.

sympy is not a project dependency; nothing in the package or tests imports
this script. From the repository root (about 12 s; exit 1 if a check fails)::

    .venv/bin/pip install sympy && .venv/bin/python tools/derive_arm_dynamics.py
"""

from __future__ import annotations

import dataclasses
import sys
import time
from types import SimpleNamespace
from unittest import mock

import numpy as np
import sympy as sp

import mobile_pointer as mp
from mobile_pointer.dynamics import hand_derived_terms
from mobile_pointer.motion import PathState
from mobile_pointer.paper import printed as paper_equations

t = sp.Symbol("t")
M_PLAT, I_PLAT, M1, I1, M2, C, I2, I2A, G, H = sp.symbols(
    "M_plat I_plat M1 I1 M2 C I2 I2a g h", positive=True
)
ANGLES, RATES, ACCS = (sp.symbols(f"th1{e} th2{e} th3{e}") for e in ("", "d", "dd"))
(TH1, TH2, TH3), (TH1D, TH2D, TH3D), (TH1DD, TH2DD, TH3DD) = ANGLES, RATES, ACCS
SD, SDD = sp.symbols("sd sdd")
MONOMIAL_VARS = (SDD, *ACCS, SD, *RATES, G)
x, y, s, *Q = (sp.Function(n)(t) for n in ("x", "y", "s", "q1", "q2", "q3"))
C2, S2, C3, S3 = sp.cos(TH2), sp.sin(TH2), sp.cos(TH3), sp.sin(TH3)
PSID = TH1D + TH2D
CHECKS: list[bool] = []


def check(name: str, ok: bool) -> None:
    CHECKS.append(bool(ok))
    print(f"  [{'ok' if ok else 'FAIL'}] {name}")


def tidy(expr: sp.Expr) -> sp.Expr:
    """Simplify (sin(2a) written out); 0 when sympy can show expr vanishes."""
    expr = sp.simplify(sp.trigsimp(sp.expand(sp.expand_trig(expr))))
    return sp.factor(sp.expand_trig(expr))


def is_zero(expr: sp.Expr) -> bool:
    return tidy(expr) == 0


def to_symbols(expr: sp.Expr) -> sp.Expr:
    """Replace q_i(t), s(t) and their derivatives by symbols; x and y roll."""
    c1, s1 = sp.cos(TH1), sp.sin(TH1)
    steps = [(x.diff(t, 2), SDD * c1 - SD * TH1D * s1), (s.diff(t, 2), SDD)]
    steps += [(y.diff(t, 2), SDD * s1 + SD * TH1D * c1)]
    steps += [(q.diff(t, 2), a) for q, a in zip(Q, ACCS, strict=True)]
    steps += [(x.diff(t), SD * c1), (y.diff(t), SD * s1), (s.diff(t), SD)]
    steps += [(q.diff(t), v) for q, v in zip(Q, RATES, strict=True)]
    out = expr.subs(steps + list(zip(Q, ANGLES, strict=True)))
    assert not out.atoms(sp.Derivative, sp.core.function.AppliedUndef), out
    return out


def lagrangian() -> tuple[sp.Expr, sp.Expr]:
    """Return (L, K) in world coordinates x, y, q1, q2, q3."""
    psi = Q[0] + Q[1]
    rot = sp.rot_ccw_axis3(psi) * sp.rot_ccw_axis2(-Q[2])  # arm axis: column 0
    com = sp.Matrix([x, y, H]) + C * rot[:, 0]
    assert com[2] == H + C * sp.sin(Q[2])  # positive tilt raises the arm
    vel = com.diff(t)
    w = sp.simplify(rot.T * rot.diff(t))  # skew matrix of the body-frame rate
    omega = sp.Matrix([w[2, 1], w[0, 2], w[1, 0]])
    k_arm = M2 * vel.dot(vel) / 2 + (omega.T * sp.diag(I2A, I2, I2) * omega)[0] / 2
    v_plat2 = x.diff(t) ** 2 + y.diff(t) ** 2
    k_turret = I1 * psi.diff(t) ** 2 / 2 + M1 * v_plat2 / 2
    kinetic = k_arm + k_turret + M_PLAT * v_plat2 / 2 + I_PLAT * Q[0].diff(t) ** 2 / 2
    return kinetic - M2 * G * com[2], kinetic


def arm_equations(lag: sp.Expr) -> list[sp.Expr]:
    return [to_symbols(lag.diff(q.diff(t)).diff(t) - lag.diff(q)) for q in Q[1:]]


def closed_forms() -> tuple[sp.Matrix, sp.Matrix]:
    """M_M and h_M as stated in docs/derivations.md (D11-D13)."""
    a = I2 + M2 * C**2
    b = a - I2A
    m11 = I1 + I2A + b * C3**2
    h11 = m11 * TH1DD - 2 * b * S3 * C3 * TH3D * PSID
    h11 -= M2 * C * C3 * (SDD * S2 - SD * TH1D * C2)
    h21 = b * S3 * C3 * PSID**2 + M2 * G * C * C3
    h21 -= M2 * C * S3 * (SDD * C2 + SD * TH1D * S2)
    return sp.Matrix([[m11, 0], [0, a]]), sp.Matrix([h11, h21])


def numeric_check(mass: sp.Matrix, bias: sp.Matrix) -> None:
    rng = np.random.default_rng(0)
    names = ("pan_link_yaw_inertia", "arm_transverse_inertia", "arm_axial_inertia")
    names += ("arm_mass", "arm_com_distance", "gravity")
    state_syms = (*ANGLES, SD, TH1D, TH2D, TH3D, SDD, TH1DD)  # PathState order
    fn = sp.lambdify([I1, I2, I2A, M2, C, G, *state_syms], (mass, bias), "numpy")
    urdf = mp.load_robot().parameters
    for label in ("URDF", "randomised"):
        worst = 0.0
        for _ in range(20):
            p = dict(zip(names, rng.uniform(0.1, 10.0, 6), strict=True))
            p = urdf if label == "URDF" else dataclasses.replace(urdf, **p)
            st = PathState(*rng.uniform(-np.pi, np.pi, 3), *rng.uniform(-5, 5, 6))
            ref = np.hstack([m.ravel() for m in hand_derived_terms(p, st).matrices()])
            got = fn(*(getattr(p, n) for n in names), *st)
            got = np.hstack([np.asarray(m, float).ravel() for m in got])
            worst = max(worst, float((np.abs(got - ref) / (1 + np.abs(ref))).max()))
        check(f"== hand_derived_terms, {label} parameters ({worst:.1e})", worst < 1e-12)


def monomials(expr: sp.Expr) -> dict[sp.Expr, sp.Expr]:
    """{monomial in the rates, accelerations and g: its (tidied) coefficient}."""
    out = {}
    for powers, coeff in sp.Poly(sp.expand(expr), *MONOMIAL_VARS).as_dict().items():
        mono = sp.Mul(*(v**e for v, e in zip(MONOMIAL_VARS, powers, strict=True)))
        if (coeff := tidy(coeff)) != 0:
            out[mono] = coeff
    return out


def show(expr: sp.Expr) -> str:
    terms = sorted(monomials(expr).items(), key=str)
    return " + ".join(f"({c})" + ("" if m == 1 else f"*{m}") for m, c in terms)


def compare(row: str, derived: sp.Expr, printed: dict[str, sp.Expr]) -> None:
    """Print each monomial where the printed h differs from the derived one."""
    d, p, owner = monomials(derived), {}, {}
    for name, term in printed.items():
        for mono, coeff in monomials(term).items():
            p[mono], owner[mono] = tidy(p.get(mono, 0) + coeff), name
    d_only = {m: c for m, c in d.items() if m not in p}
    for mono in sorted(p, key=lambda m: (owner[m], str(m))):
        who, coeff = f"printed {row} {owner[mono]}: ({p[mono]})*{mono}", p[mono]
        if mono in d:
            if (diff := tidy(coeff - d[mono])) != 0:
                print(f"  {who}; coefficient off by {diff}")
            continue
        pairs = [(m, k) for m in d_only for k in (1, -1) if is_zero(coeff - k * d[m])]
        if not pairs:
            print(f"  {who}; the derivation has no {mono} term")
            continue
        other, sign = pairs[0]
        flip = "and the opposite sign " if sign < 0 else ""
        print(f"  {who}; uses {mono} {flip}where the derivation has {other}")
        d_only.pop(other)
    for mono, coeff in d_only.items():
        print(f"  printed {row} lacks the derived ({coeff})*{mono}")


def main() -> int:
    start = time.perf_counter()
    lag, kinetic = lagrangian()
    eqs = arm_equations(lag)
    mass = sp.Matrix([[tidy(e.diff(a)) for a in ACCS[1:]] for e in eqs])
    bias = sp.Matrix([e.subs(dict.fromkeys(ACCS[1:], 0)) for e in eqs])
    print(f"Derived (Lagrange for theta2, theta3; {time.perf_counter() - start:.1f} s)")
    print(f"  M_M = {mass.tolist()}")
    for i, h in enumerate(bias):
        print(f"  h{i + 1}1 = {show(h)}")
    print("Checks:")
    check("h_M holds no arm acceleration", not bias.free_symbols & set(ACCS[1:]))
    closed_m, closed_h = closed_forms()
    check(
        "M_M == closed form of docs/derivations.md (D11-D13)",
        all(map(is_zero, mass - closed_m)),
    )
    check(
        "h_M == closed form of docs/derivations.md (D11-D13)",
        all(map(is_zero, bias - closed_h)),
    )
    roll = {x.diff(t): s.diff(t) * sp.cos(Q[0]), y.diff(t): s.diff(t) * sp.sin(Q[0])}
    early = arm_equations(lag.subs(roll))
    same = all(is_zero(a - b) for a, b in zip(early, eqs, strict=True))
    check("rolling constraint imposed before differentiating: same equations", same)
    numeric_check(mass, bias)

    print("Printed (paper_equations.py) against derived, I2a kept:")
    params = SimpleNamespace(
        pan_link_yaw_inertia=I1, arm_transverse_inertia=I2, arm_mass=M2,
        arm_com_distance=C, gravity=G, platform_mass=M_PLAT,
        platform_yaw_inertia=I_PLAT, pan_link_mass=M1,
    )  # fmt: skip
    state = PathState(*ANGLES, SD, TH1D, TH2D, TH3D, SDD, TH1DD)
    with mock.patch.object(paper_equations, "math", sp):  # sympy's cos and sin
        printed = paper_equations.printed_arm_terms(params, state, TH2DD)
        printed_k = sp.nsimplify(paper_equations.printed_kinetic_energy(params, state))
    m_printed = sp.Matrix([[printed.m11, printed.m12], [printed.m12, printed.m22]])
    print(f"  printed M_M - derived: {(m_printed - mass).applyfunc(tidy).tolist()}")
    compare("h11", bias[0], printed.h_pan)
    compare("h21", bias[1], printed.h_tilt)
    derived_k = to_symbols(kinetic)
    print(f"  printed K (Eq. 10) - derived: {show(printed_k - derived_k)}")
    errata = {  # printed - derived, as docs/errata.md describes it
        "K: E7 + E8 + E9": (printed_k - derived_k,
            I1 * (TH1D**2 + TH2D**2 - PSID**2) / 2  # E7: K1 squares rates apart
            + M2 * C**2 * C3**2 * (TH3**2 - TH3D**2) / 2  # E8: angle for rate
            - I2A * S3**2 * PSID**2 / 2),  # E9: no axial spin
        "h11: E11 + E12 + E15 + E16": (sum(printed.h_pan.values()) - bias[0],
            -M2 * C * C3 * S2 * (TH2DD - SDD)  # E11: pan acc. for path acc.
            - M2 * C * C3 * C2 * SD * (TH2D + TH1D)  # E12: -sd th2d for sd th1d
            - I2A * S3**2 * TH1DD - 2 * I2A * S3 * C3 * TH3D * PSID),  # E15, E16
        "h21: E13 + E16": (sum(printed.h_tilt.values()) - bias[1],
            -M2 * C * C3 * SD * TH3D + I2A * S3 * C3 * PSID**2),  # E13, E16
    }  # fmt: skip
    for name, (found, expected) in errata.items():
        check(f"printed - derived {name}, nothing else", is_zero(found - expected))
    ok, took = sum(CHECKS), time.perf_counter() - start
    print(f"{ok} passed, {len(CHECKS) - ok} failed ({took:.1f} s)")
    return 0 if all(CHECKS) else 1


if __name__ == "__main__":
    sys.exit(main())
