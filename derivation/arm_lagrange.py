#!/usr/bin/env python3
"""Equations of motion of the flexible arm (paper II-A, eqs. 1-5) by Lagrange's equations.

An independent check of src/arm/equations.rs. Starting from the position of an arm point,

    r_p = r0 e(theta6) + (x + u) e(theta) + v e(theta + 90 deg),  e(a) = (cos a, sin a),
    v = sum_r psi_r(x) q_r,  u = -1/2 sum_rs q_r q_s S_rs(x),  S_rs(x) = int_0^x psi_r' psi_s',

the script forms the kinetic energy density mu/2 |dr_p/dt|^2, keeps the terms up to second order
in the modal coordinates and rates (a bookkeeping factor eps on every q_r), integrates over the
length by mapping each spatial monomial to an integral symbol, adds the rigid base (I6), the
elastic energy 1/2 q'Kq, gravity along -Y for arm and base, modal damping -C qdot, and applies
Lagrange's equations for n = 2 modes. It then evaluates M(q) and h(q, z) (M zdot = h + Q) for a
few random states and integral values and writes physics/tests/fixtures/arm_equations.json.

Run from the repository root:  python derivation/arm_lagrange.py [OUTPUT.json]   (needs sympy)
"""

import json
import os
import random
import sys

import sympy as sp

N_MODES = 2
N_CASES = 4
SEED = 20240611

t = sp.Symbol("t")
eps = sp.Symbol("epsilon")
mu, L, r0, g0, i6, m6, r6g = sp.symbols("mu L r0 g0 I6 m6 r6G")
x = sp.Symbol("x")

# Generalised coordinates as functions of time.
th6 = sp.Function("theta6")(t)
th = sp.Function("theta")(t)
qs = [sp.Function(f"q{r + 1}")(t) for r in range(N_MODES)]
coords = [th6, th] + qs

# Mode values at a point x and the inner integrals S_rs(x) (symmetric), as plain symbols.
psi = sp.symbols(f"psi1:{N_MODES + 1}")
S = sp.Matrix(N_MODES, N_MODES, lambda r, s: sp.Symbol(f"S{min(r, s) + 1}{max(r, s) + 1}"))

# Integral symbols: int psi_r, int x psi_r, int psi_r psi_s, int S_rs, int x S_rs (all dx over L).
I_psi = sp.symbols(f"Ipsi1:{N_MODES + 1}")
I_xpsi = sp.symbols(f"Ixpsi1:{N_MODES + 1}")
I_pp = sp.Matrix(N_MODES, N_MODES, lambda r, s: sp.Symbol(f"Ipp{min(r, s) + 1}{max(r, s) + 1}"))
I_S = sp.Matrix(N_MODES, N_MODES, lambda r, s: sp.Symbol(f"IS{min(r, s) + 1}{max(r, s) + 1}"))
I_xS = sp.Matrix(N_MODES, N_MODES, lambda r, s: sp.Symbol(f"IxS{min(r, s) + 1}{max(r, s) + 1}"))
K = sp.Matrix(N_MODES, N_MODES, lambda r, s: sp.Symbol(f"K{min(r, s) + 1}{max(r, s) + 1}"))
C = sp.Matrix(N_MODES, N_MODES, lambda r, s: sp.Symbol(f"C{min(r, s) + 1}{max(r, s) + 1}"))


def e(a):
    return sp.Matrix([sp.cos(a), sp.sin(a)])


def truncate(expr, order=2):
    """Keep the terms of degree <= order in eps, then drop eps."""
    expr = sp.expand(expr)
    return sum(expr.coeff(eps, k) for k in range(order + 1))


def integrate_over_length(density):
    """int_0^L density dx, with density a polynomial in x, psi_r and S_rs."""
    spatial = [x, *psi, *sorted(set(S), key=str)]
    poly = sp.Poly(sp.expand(density), *spatial)
    total = 0
    for monom, coeff in poly.terms():
        powers = dict(zip(spatial, monom))
        px = powers.pop(x)
        active = [(sym, p) for sym, p in powers.items() if p]
        total += coeff * spatial_integral(px, active)
    return total


def spatial_integral(px, active):
    psi_idx = {sym: i for i, sym in enumerate(psi)}
    if not active:
        return L ** (px + 1) / (px + 1)
    if len(active) == 1 and active[0][1] == 1:
        sym = active[0][0]
        if sym in psi_idx and px in (0, 1):
            return (I_psi, I_xpsi)[px][psi_idx[sym]]
        if sym not in psi_idx and px in (0, 1):
            r, s = (int(c) - 1 for c in str(sym)[1:])
            return (I_S, I_xS)[px][r, s]
    factors = [sym for sym, p in active for _ in range(p)]
    if px == 0 and len(factors) == 2 and all(f in psi_idx for f in factors):
        return I_pp[psi_idx[factors[0]], psi_idx[factors[1]]]
    raise ValueError(f"monomial beyond second order: x^{px} {active}")


def energies():
    """Truncated T and V as functions of the coordinates."""
    q_eps = [eps * q for q in qs]
    v = sum(p * q for p, q in zip(psi, q_eps))
    u = -sp.Rational(1, 2) * sum(
        q_eps[r] * q_eps[s] * S[r, s] for r in range(N_MODES) for s in range(N_MODES)
    )
    r_p = r0 * e(th6) + (x + u) * e(th) + v * e(th + sp.pi / 2)
    vel = r_p.diff(t)
    t_density = truncate(sp.Rational(1, 2) * mu * vel.dot(vel))
    kinetic = sp.Rational(1, 2) * i6 * th6.diff(t) ** 2 + integrate_over_length(t_density)
    v_density = truncate(mu * g0 * r_p[1])
    elastic = sp.Rational(1, 2) * sum(
        K[r, s] * qs[r] * qs[s] for r in range(N_MODES) for s in range(N_MODES)
    )
    potential = elastic + m6 * g0 * r6g * sp.sin(th6) + integrate_over_length(v_density)
    return kinetic, potential


def equations(kinetic, potential):
    """Mass matrix and h = M zdot - (Lagrange terms) with zdot = 0, Q = 0."""
    rates = [c.diff(t) for c in coords]
    accs = [c.diff(t, 2) for c in coords]
    dq = [qs[r].diff(t) for r in range(N_MODES)]
    damping = [0, 0] + [sum(C[r, s] * dq[s] for s in range(N_MODES)) for r in range(N_MODES)]
    lagrange = []
    for c, rate, d in zip(coords, rates, damping):
        dT = kinetic.diff(rate)
        lagrange.append(dT.diff(t) - kinetic.diff(c) + potential.diff(c) + d)
    mass = sp.Matrix(len(coords), len(coords), lambda i, j: lagrange[i].diff(accs[j]))
    at_rest_acc = {a: 0 for a in accs}
    h = sp.Matrix([-lag.subs(at_rest_acc) for lag in lagrange])
    return mass, h


def to_symbols(exprs):
    """Replace q(t), qdot(t) by plain symbols for evaluation."""
    q_sym = sp.symbols(f"Q0:{len(coords)}")
    z_sym = sp.symbols(f"Z0:{len(coords)}")
    rates = {c.diff(t): z for c, z in zip(coords, z_sym)}
    values = {c: q for c, q in zip(coords, q_sym)}
    return [sp.sympify(ex).subs(rates).subs(values) for ex in exprs], q_sym, z_sym


def random_symmetric(rng, scale):
    m = [[0.0] * N_MODES for _ in range(N_MODES)]
    for r in range(N_MODES):
        for s in range(r, N_MODES):
            m[r][s] = m[s][r] = rng.uniform(-scale, scale)
    return m


def random_case(rng):
    """Random parameters, primitive integrals and state (plausible magnitudes, not physical)."""
    p = {
        "mu": rng.uniform(0.1, 0.5),
        "L": rng.uniform(1.0, 2.0),
        "r0": rng.uniform(0.05, 0.2),
        "g0": rng.uniform(5.0, 12.0),
        "I6": rng.uniform(1e-3, 1e-2),
        "m6": rng.uniform(0.1, 1.0),
        "r6G": rng.uniform(-0.1, 0.1),
        "Ipsi": [rng.uniform(-1, 1) for _ in range(N_MODES)],
        "Ixpsi": [rng.uniform(-1, 1) for _ in range(N_MODES)],
        "Ipp": random_symmetric(rng, 1.0),
        "IS": random_symmetric(rng, 5.0),
        "IxS": random_symmetric(rng, 5.0),
        "K": random_symmetric(rng, 500.0),
        "C": random_symmetric(rng, 0.5),
        "q": [rng.uniform(-3, 3), rng.uniform(-3, 3)]
        + [rng.uniform(-0.1, 0.1) for _ in range(N_MODES)],
        "z": [rng.uniform(-3, 3), rng.uniform(-3, 3)]
        + [rng.uniform(-2, 2) for _ in range(N_MODES)],
    }
    return p


def substitution(p):
    subs = {mu: p["mu"], L: p["L"], r0: p["r0"], g0: p["g0"], i6: p["I6"], m6: p["m6"],
            r6g: p["r6G"]}
    for r in range(N_MODES):
        subs[I_psi[r]] = p["Ipsi"][r]
        subs[I_xpsi[r]] = p["Ixpsi"][r]
        for s in range(N_MODES):
            for mat, key in ((I_pp, "Ipp"), (I_S, "IS"), (I_xS, "IxS"), (K, "K"), (C, "C")):
                subs[mat[r, s]] = p[key][r][s]
    return subs


def paper_coefficients(p):
    """The paper's eqs. 9-16 from the primitive integrals (what src/arm/integrals.rs stores)."""
    scale = lambda m, f: [[f * v for v in row] for row in m]
    return {
        "mu": p["mu"], "length": p["L"], "r0": p["r0"], "g0": p["g0"],
        "i0": p["mu"] * p["L"] ** 3 / 3,
        "j": scale(p["IS"], p["mu"] * p["r0"]),
        "b": [p["mu"] * p["r0"] * v for v in p["Ipsi"]],
        "m": scale(p["Ipp"], p["mu"]),
        "h_mat": scale(p["IxS"], p["mu"]),
        "a": [p["mu"] * v for v in p["Ixpsi"]],
        "g_mat": scale(p["IS"], p["mu"] * p["g0"]),
        "g_vec": [p["mu"] * p["g0"] * v for v in p["Ipsi"]],
        "k": p["K"],
        "damping": p["C"],
        "base_inertia": p["I6"], "base_mass": p["m6"], "base_center_of_mass": p["r6G"],
    }


def main():
    kinetic, potential = energies()
    mass, h = equations(kinetic, potential)
    dim = len(coords)
    exprs, q_sym, z_sym = to_symbols(list(mass) + list(h) + [kinetic, potential])
    rng = random.Random(SEED)
    cases = []
    for _ in range(N_CASES):
        p = random_case(rng)
        subs = substitution(p)
        subs.update(dict(zip(q_sym, p["q"])))
        subs.update(dict(zip(z_sym, p["z"])))
        values = [float(ex.evalf(30, subs=subs)) for ex in exprs]
        case = paper_coefficients(p)
        case["q"], case["z"] = p["q"], p["z"]
        case["mass_matrix"] = [values[i * dim:(i + 1) * dim] for i in range(dim)]
        case["h"] = values[dim * dim:dim * dim + dim]
        case["kinetic"], case["potential"] = values[-2], values[-1]
        cases.append(case)
    out = {
        "generator": "derivation/arm_lagrange.py",
        "description": "M(q) and h(q, z) of M zdot = h + Q (Q = 0) for q = (theta6, theta, q1, q2), "
        "with random coefficient values (eqs. 9-16), damping matrix C and base data; "
        "kinetic and potential energy at the same state.",
        "modes": N_MODES,
        "cases": cases,
    }
    here = os.path.dirname(os.path.abspath(__file__))
    default = os.path.join(here, "..", "physics", "tests", "fixtures", "arm_equations.json")
    path = sys.argv[1] if len(sys.argv) > 1 else default
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    print(f"wrote {os.path.normpath(path)}: {N_CASES} cases, {N_MODES} modes")
    print("mass matrix entries (symbolic):")
    for i in range(dim):
        for j in range(i, dim):
            print(f"  M[{i}{j}] =", sp.simplify(exprs[i * dim + j]))


if __name__ == "__main__":
    main()
