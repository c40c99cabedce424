#!/usr/bin/env python3
"""Check the formulas written in ROSS_NOTES.md against the ROSS fixtures.

Pure Python + numpy (no ROSS needed). Re-implements, from the notes only,
  * the lateral 8x8 M, K, G of a ShaftElement (cylindrical and conical),
  * DiskElement.from_geometry,
  * ROSS's coefficient-table interpolation (PCHIP / linear + extrapolation),
  * a lateral-only (4 DOF/node) assembly + state-space eigen solve,
and compares them with element_matrices.json, cylindrical.matrices.json and
every <name>.toml / <name>.modes.json pair. It is a reference for the Rust
importer: the same steps, in Python.

    python3 tools/ross/check_notes.py
"""

import json
import math
import sys
import tomllib
from pathlib import Path

import numpy as np

FIX = Path(__file__).resolve().parents[2] / "crates/bbsim-core/tests/fixtures/ross"


# ---------------------------------------------------------------- shaft element
def section(L, idl, odl, idr, odr):
    A_l = math.pi * (odl**2 - idl**2) / 4
    Ie_l = math.pi * (odl**4 - idl**4) / 64
    roj, rij, rok, rik = odl / 2, idl / 2, odr / 2, idr / 2
    dro, dri = rok - roj, rik - rij
    a1 = 2 * math.pi * (roj * dro - rij * dri) / A_l
    a2 = math.pi * (roj**3 * dro - rij**3 * dri) / Ie_l
    b1 = math.pi * (dro**2 - dri**2) / A_l
    b2 = 3 * math.pi * (roj**2 * dro**2 - rij**2 * dri**2) / (2 * Ie_l)
    gama = math.pi * (roj * dro**3 - rij * dri**3) / Ie_l
    delta = math.pi * (dro**4 - dri**4) / (4 * Ie_l)
    A = A_l * (1 + a1 / 2 + b1 / 4)
    Ie = Ie_l * (1 + a2 / 2 + b2 / 4 + gama / 8 + delta / 16)
    return dict(A_l=A_l, Ie_l=Ie_l, a1=a1, a2=a2, b1=b1, b2=b2, gama=gama, delta=delta,
                A=A, Ie=Ie)


def kappa_phi(L, idl, odl, idr, odr, E, G_s, s, shear_effects=True, method="cowper"):
    if not shear_effects:
        return None, 0.0
    nu = E / (2 * G_s) - 1
    r = ((idl + idr) / 2) / ((odl + odr) / 2)
    r2 = r * r
    r12 = (1 + r2) ** 2
    if method == "cowper":
        kappa = 6 * r12 * (1 + nu) / (r12 * (7 + 6 * nu) + r2 * (20 + 12 * nu))
    else:  # hutchinson
        kappa = 6 * r12 * (1 + nu) / (
            r12 * (7 + 12 * nu + 4 * nu**2) + 4 * r2 * (5 + 6 * nu + 2 * nu**2)
        )
    phi = 12 * E * s["Ie"] / (G_s * kappa * s["A"] * L**2)
    return kappa, phi


def pat_sym(a, b, c, d, e, f, g, h, i, j):
    """Lateral 8x8 pattern used by the translational mass (m1..m10)."""
    m1, m2, m3, m4, m5, m6, m7, m8, m9, m10 = a, b, c, d, e, f, g, h, i, j
    return np.array([
        [ m1,   0,   0,  m2,  m3,   0,   0, -m4],
        [  0,  m1, -m2,   0,   0,  m3,  m4,   0],
        [  0, -m2,  m5,   0,   0, -m6, -m7,   0],
        [ m2,   0,   0,  m5,  m6,   0,   0, -m7],
        [ m3,   0,   0,  m6,  m8,   0,   0, -m9],
        [  0,  m3, -m6,   0,   0,  m8,  m9,   0],
        [  0,  m4, -m7,   0,   0,  m9, m10,   0],
        [-m4,   0,   0, -m7, -m9,   0,   0, m10],
    ], dtype=float)  # fmt: skip


def pat_rot(a, b, c, d, e, f):
    """Lateral 8x8 pattern of rotary mass (m11..m16) and of K (k1..k6)."""
    p1, p2, p3, p4, p5, p6 = a, b, c, d, e, f
    return np.array([
        [ p1,   0,   0,  p2, -p1,   0,   0,  p3],
        [  0,  p1, -p2,   0,   0, -p1, -p3,   0],
        [  0, -p2,  p4,   0,   0,  p2,  p5,   0],
        [ p2,   0,   0,  p4, -p2,   0,   0,  p5],
        [-p1,   0,   0, -p2,  p1,   0,   0, -p3],
        [  0, -p1,  p2,   0,   0,  p1,  p3,   0],
        [  0, -p3,  p5,   0,   0,  p3,  p6,   0],
        [ p3,   0,   0,  p5, -p3,   0,   0,  p6],
    ], dtype=float)  # fmt: skip


def pat_gyro(g1, g2, g3, g4, g5, g6):
    return np.array([
        [  0,  g1, -g2,   0,   0, -g1, -g3,   0],
        [-g1,   0,   0, -g2,  g1,   0,   0, -g3],
        [ g2,   0,   0,  g4, -g2,   0,   0, -g5],
        [  0,  g2, -g4,   0,   0, -g2,  g5,   0],
        [  0, -g1,  g2,   0,   0,  g1,  g3,   0],
        [ g1,   0,   0,  g2, -g1,   0,   0,  g3],
        [ g3,   0,   0, -g5, -g3,   0,   0,  g6],
        [  0,  g3,  g5,   0,   0, -g3, -g6,   0],
    ], dtype=float)  # fmt: skip


def rot_coeffs(phi, L, a2, b2, gama, delta):
    m11 = 252 + 126 * a2 + 72 * b2 + 45 * gama + 30 * delta
    m12 = (21 - 105 * phi + a2 * (21 - 42 * phi) + b2 * (15 - 21 * phi)
           + gama * (10.5 - 12 * phi) + delta * (7.5 - 7.5 * phi)) * L
    m13 = (21 - 105 * phi - 63 * a2 * phi - b2 * (6 + 42 * phi)
           - gama * (7.5 + 30 * phi) - delta * (7.5 + 22.5 * phi)) * L
    m14 = (28 + 35 * phi + 70 * phi**2 + a2 * (7 - 7 * phi + 17.5 * phi**2)
           + b2 * (4 - 7 * phi + 7 * phi**2) + gama * (2.75 - 5 * phi + 3.5 * phi**2)
           + delta * (2 - 3.5 * phi + 2 * phi**2)) * L**2
    m15 = (7 + 35 * phi - 35 * phi**2 + a2 * (3.5 + 17.5 * phi - 17.5 * phi**2)
           + b2 * (3 + 10.5 * phi - 10.5 * phi**2) + gama * (2.75 + 7 * phi - 7 * phi**2)
           + delta * (2.5 + 5 * phi - 5 * phi**2)) * L**2
    m16 = (28 + 35 * phi + 70 * phi**2 + a2 * (21 + 42 * phi + 52.5 * phi**2)
           + b2 * (18 + 42 * phi + 42 * phi**2) + gama * (16.25 + 40 * phi + 35 * phi**2)
           + delta * (15 + 37.5 * phi + 30 * phi**2)) * L**2
    return m11, m12, m13, m14, m15, m16


def shaft_lateral(L, idl, odl, idr, odr, rho, E, G_s, shear_effects=True,
                  rotary_inertia=True, gyroscopic=True, method="cowper", axial_force=0.0, torque=0.0):
    s = section(L, idl, odl, idr, odr)
    _, phi = kappa_phi(L, idl, odl, idr, odr, E, G_s, s, shear_effects, method)
    a1, a2, b1, b2, gama, delta = (s[k] for k in ("a1", "a2", "b1", "b2", "gama", "delta"))
    p, p2 = phi, phi**2
    m1 = (468 + 882 * p + 420 * p2) + a1 * (108 + 210 * p + 105 * p2) + b1 * (38 + 78 * p + 42 * p2)
    m2 = ((66 + 115.5 * p + 52.5 * p2) + a1 * (21 + 40.5 * p + 21 * p2) + b1 * (8.5 + 18 * p + 10.5 * p2)) * L
    m3 = (162 + 378 * p + 210 * p2) + a1 * (81 + 189 * p + 105 * p2) + b1 * (46 + 111 * p + 63 * p2)
    m4 = ((39 + 94.5 * p + 52.5 * p2) + a1 * (18 + 40.5 * p + 21 * p2) + b1 * (9.5 + 21 * p + 10.5 * p2)) * L
    m5 = ((12 + 21 * p + 10.5 * p2) + a1 * (4.5 + 9 * p + 5.25 * p2) + b1 * (2 + 4.5 * p + 3 * p2)) * L**2
    m6 = ((39 + 94.5 * p + 52.5 * p2) + a1 * (21 + 54 * p + 31.5 * p2) + b1 * (12.5 + 34.5 * p + 21 * p2)) * L
    m7 = ((9 + 21 * p + 10.5 * p2) + a1 * (4.5 + 10.5 * p + 5.25 * p2) + b1 * (2.5 + 6 * p + 3 * p2)) * L**2
    m8 = (468 + 882 * p + 420 * p2) + a1 * (360 + 672 * p + 315 * p2) + b1 * (290 + 540 * p + 252 * p2)
    m9 = ((66 + 115.5 * p + 52.5 * p2) + a1 * (45 + 75 * p + 31.5 * p2) + b1 * (32.5 + 52.5 * p + 21 * p2)) * L
    m10 = ((12 + 21 * p + 10.5 * p2) + a1 * (7.5 + 12 * p + 5.25 * p2) + b1 * (5 + 7.5 * p + 3 * p2)) * L**2
    M = pat_sym(m1, m2, m3, m4, m5, m6, m7, m8, m9, m10) * rho * s["A_l"] * L / (1260 * (1 + p) ** 2)
    r = rot_coeffs(phi, L, a2, b2, gama, delta)
    if rotary_inertia:
        m11, m12, m13, m14, m15, m16 = r  # NB: -m15 sits where K has +k5
        M = M + pat_rot(m11, m12, m13, m14, -m15, m16) * rho * s["Ie_l"] / (210 * L * (1 + p) ** 2)
    G = (pat_gyro(*r) * rho * s["Ie_l"] * 2 / (210 * L * (1 + p) ** 2)
         if gyroscopic else np.zeros((8, 8)))
    k1 = 1260 + 630 * a2 + 504 * b2 + 441 * gama + 396 * delta
    q = 105 * a2 + 105 * b2 + 94.5 * gama + 84 * delta
    k2 = (630 + 210 * a2 + 147 * b2 + 126 * gama + 114 * delta - p * q) * L
    k3 = (630 + 420 * a2 + 357 * b2 + 315 * gama + 282 * delta + p * q) * L
    k4 = (420 + 210 * p + 105 * p2 + a2 * (105 + 52.5 * p2) + b2 * (56 - 35 * p + 35 * p2)
          + gama * (42 - 42 * p + 26.25 * p2) + delta * (36 - 42 * p + 21 * p2)) * L**2
    k5 = (210 - 210 * p - 105 * p2 + a2 * (105 - 105 * p - 52.5 * p2) + b2 * (91 - 70 * p - 35 * p2)
          + gama * (84 - 52.5 * p - 26.25 * p2) + delta * (78 - 42 * p - 21 * p2)) * L**2
    k6 = (420 + 210 * p + 105 * p2 + a2 * (315 + 210 * p + 52.5 * p2) + b2 * (266 + 175 * p + 35 * p2)
          + gama * (231 + 147 * p + 26.25 * p2) + delta * (204 + 126 * p + 21 * p2)) * L**2
    k7 = 12 + 6 * a1 + 4 * b1
    k8 = (6 + 3 * a1 + 2 * b1) * L
    k9 = (3 + 1.5 * a1 + b1) * L**2
    K1 = pat_rot(k1, k2, k3, k4, k5, k6) * s["Ie_l"] / 105
    K2 = pat_rot(k7, k8, k8, k9, k9, k9) * s["Ie"] * p * s["A_l"] / s["A"]
    K = E / (L**3 * (1 + p) ** 2) * (K1 + K2)
    return M, K + axial_force_torque(L, p, axial_force, torque), G


def axial_force_torque(L, p, axial_force, torque):
    """Section 2.6: Kaf + Ktq."""
    k10, k11 = 36 + 60 * p + 30 * p**2, 3 * L
    k12, k13 = (4 + 5 * p + 2.5 * p**2) * L**2, (1 + 5 * p + 2.5 * p**2) * L**2
    kaf = axial_force / (30 * L * (1 + p) ** 2) * np.array([
        [k10, 0, 0, k11, -k10, 0, 0, k11],
        [0, k10, -k11, 0, 0, -k10, -k11, 0],
        [0, -k11, k12, 0, 0, k11, -k13, 0],
        [k11, 0, 0, k12, -k11, 0, 0, -k13],
        [-k10, 0, 0, -k11, k10, 0, 0, -k11],
        [0, -k10, k11, 0, 0, k10, k11, 0],
        [0, -k11, -k13, 0, 0, k11, k12, 0],
        [k11, 0, 0, -k13, -k11, 0, 0, k12]])
    h = L / 2
    ktq = torque / L * np.array([
        [0, 0, 1, 0, 0, 0, -1, 0],
        [0, 0, 0, 1, 0, 0, 0, -1],
        [1, 0, 0, -h, -1, 0, 0, h],
        [0, 1, h, 0, 0, -1, -h, 0],
        [0, 0, -1, 0, 0, 0, 1, 0],
        [0, 0, 0, -1, 0, 0, 0, 1],
        [-1, 0, 0, -h, 1, 0, 0, h],
        [0, -1, h, 0, 0, 1, -h, 0]])
    return kaf + ktq


# ---------------------------------------------------------------- tables
def pchip_slopes(x, y):
    n = len(x)
    h = np.diff(x)
    m = np.diff(y) / h
    if n == 2:
        return np.array([m[0], m[0]])
    d = np.zeros(n)
    for k in range(1, n - 1):
        if m[k - 1] == 0 or m[k] == 0 or np.sign(m[k - 1]) != np.sign(m[k]):
            d[k] = 0.0
        else:
            w1 = 2 * h[k] + h[k - 1]
            w2 = h[k] + 2 * h[k - 1]
            d[k] = (w1 + w2) / (w1 / m[k - 1] + w2 / m[k])

    def edge(h0, h1, m0, m1):
        dd = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
        if np.sign(dd) != np.sign(m0):
            return 0.0
        if np.sign(m0) != np.sign(m1) and abs(dd) > 3 * abs(m0):
            return 3 * m0
        return dd

    d[0] = edge(h[0], h[1], m[0], m[1])
    d[-1] = edge(h[-1], h[-2], m[-1], m[-2])
    return d


def table_eval(x, y, xq, interpolation="pchip"):
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = len(x)
    if n == 1:
        return y[0]
    if n == 2 or interpolation == "linear":
        k = int(np.clip(np.searchsorted(x, xq) - 1, 0, n - 2))  # end segments extrapolate
        return y[k] + (y[k + 1] - y[k]) * (xq - x[k]) / (x[k + 1] - x[k])
    d = pchip_slopes(x, y)
    if xq < x[0]:
        return y[0] + (xq - x[0]) * d[0]
    if xq > x[-1]:
        return y[-1] + (xq - x[-1]) * d[-1]
    k = int(np.clip(np.searchsorted(x, xq, side="right") - 1, 0, n - 2))
    hk = x[k + 1] - x[k]
    t = (xq - x[k]) / hk
    h00 = 2 * t**3 - 3 * t**2 + 1
    h10 = t**3 - 2 * t**2 + t
    h01 = -2 * t**3 + 3 * t**2
    h11 = t**3 - t**2
    return h00 * y[k] + h10 * hk * d[k] + h01 * y[k + 1] + h11 * hk * d[k + 1]


# ---------------------------------------------------------------- assembly
def assemble_lateral(model, speed):
    """Lateral-only (4 DOF per shaft node, 2 per off-shaft node) M, C, K, G from a
    ROSS TOML dict, following ROSS_NOTES.md sections 2-4 (coefficients at speed)."""
    shafts = sorted((v for k, v in model.items() if k.startswith("ShaftElement_")),
                    key=lambda e: e["n"])
    couplings = [v for k, v in model.items() if k.startswith("CouplingElement_")]
    n_shaft_nodes = max(e["n"] for e in shafts + couplings) + 2
    extra = sorted({v["n"] for k, v in model.items() if k.startswith("PointMass_")})
    col = {}
    for node in range(n_shaft_nodes):
        col[node] = 4 * node
    for i, node in enumerate(extra):
        col[node] = 4 * n_shaft_nodes + 2 * i
    ndof = 4 * n_shaft_nodes + 2 * len(extra)
    M, C, K, G = (np.zeros((ndof, ndof)) for _ in range(4))

    for e in shafts:
        mat = e["material"]
        Me, Ke, Ge = shaft_lateral(e["L"], e["idl"], e["odl"], e["idr"], e["odr"],
                                   mat["rho"], mat["E"], mat["G_s"], e["shear_effects"],
                                   e["rotary_inertia"], e["gyroscopic"], e["shear_method_calc"],
                                   e.get("axial_force", 0.0), e.get("torque", 0.0))
        d = list(range(col[e["n"]], col[e["n"]] + 8))
        ix = np.ix_(d, d)
        M[ix] += Me
        K[ix] += Ke
        G[ix] += Ge
        C[ix] += e.get("alpha", 0.0) * Me + e.get("beta", 0.0) * Ke
    for e in couplings:  # section 3.5: two disks and springs/dampers between the nodes
        i = col[e["n"]]
        for j, (m, ip, id_) in enumerate([(e["m_l"], e["Ip_l"], e["Id_l"] or e["Ip_l"] / 2),
                                          (e["m_r"], e["Ip_r"], e["Id_r"] or e["Ip_r"] / 2)]):
            b = i + 4 * j
            M[b, b] += m
            M[b + 1, b + 1] += m
            M[b + 2, b + 2] += id_
            M[b + 3, b + 3] += id_
            G[b + 2, b + 3] += ip
            G[b + 3, b + 2] -= ip
        for d, (kk, cc) in enumerate([("kt_x", "ct_x"), ("kt_y", "ct_y"), ("kr_x", "cr_x"),
                                      ("kr_y", "cr_y")]):
            ix = np.ix_([i + d, i + 4 + d], [i + d, i + 4 + d])
            K[ix] += e.get(kk, 0.0) * np.array([[1.0, -1.0], [-1.0, 1.0]])
            C[ix] += e.get(cc, 0.0) * np.array([[1.0, -1.0], [-1.0, 1.0]])
    bearings = []
    for k, e in model.items():
        if k.startswith("DiskElement_"):
            i = col[e["n"]]
            M[i, i] += e["m"]
            M[i + 1, i + 1] += e["m"]
            M[i + 2, i + 2] += e["Id"]
            M[i + 3, i + 3] += e["Id"]
            G[i + 2, i + 3] += e["Ip"]
            G[i + 3, i + 2] -= e["Ip"]
        elif k.startswith("PointMass_"):
            i = col[e["n"]]
            M[i, i] += e["mx"]
            M[i + 1, i + 1] += e["my"]
        elif k.startswith(("BearingElement_", "SealElement_")):
            axis = e.get("frequency", e.get("speed"))
            interp = e.get("interpolation", "pchip")
            grid = "speed" in e and "frequency" in e

            def val(c, e=e, axis=axis, interp=interp, grid=grid):
                v = e[c]
                if grid and len(v) > 1:
                    # section 3.3: a 2-D table, along speed (each frequency column), then along
                    # frequency, both at the rotor speed
                    cols = [table_eval(e["speed"], [row[j] for row in v], speed, interp)
                            for j in range(len(e["frequency"]))]
                    return table_eval(e["frequency"], cols, speed, interp)
                if grid:
                    return v[0][0] if isinstance(v[0], list) else v[0]
                return v[0] if axis is None else table_eval(axis, v, speed, interp)

            kb = np.array([[val("kxx"), val("kxy")], [val("kyx"), val("kyy")]])
            cb = np.array([[val("cxx"), val("cxy")], [val("cyx"), val("cyy")]])
            mb = np.array([[val("mxx"), val("mxy")], [val("myx"), val("myy")]])
            d = [col[e["n"]], col[e["n"]] + 1]
            if "n_link" in e:
                d += [col[e["n_link"]], col[e["n_link"]] + 1]
                kb, cb, mb = (np.block([[a, -a], [-a, a]]) for a in (kb, cb, mb))
            ix = np.ix_(d, d)
            bearings.append((ix, kb, cb, mb))
    # section 4.1: the rotor-level alpha/beta, if given, replace the element damping
    p = model.get("parameters", {})
    if p.get("alpha", 0.0) != 0.0 or p.get("beta", 0.0) != 0.0:
        C = p["alpha"] * M + p["beta"] * K
    for ix, kb, cb, mb in bearings:
        K[ix] += kb
        C[ix] += cb
        M[ix] += mb
    if "modal_damping_ratio" in p and not np.any(C):
        # section 4.5: from the modes of M(0), K(0), bearings (and their added mass) at speed 0
        M0, _, K0, _ = assemble_lateral(model, 0.0) if speed != 0.0 else (M, C, K, G)
        C = modal_damping(model, M0, K0, p["modal_damping_ratio"], p.get("default_damping_ratio", 0.0))
    return M, C, K, G


def eigh(K, M):
    """K phi = w2 M phi, M symmetric positive definite: w2 ascending, phi.T M phi = I."""
    L = np.linalg.cholesky(M)
    Li = np.linalg.inv(L)
    w2, y = np.linalg.eigh(Li @ K @ Li.T)
    return w2, Li.T @ y


def axial_torsional_frequencies(model):
    """Section 4.5: frequencies of the axial and torsional blocks of M(0), K(0) (shaft-node
    DOF only; bars of section 2.7, disks, couplings, bearings' kzz at speed 0)."""
    shafts = [v for k, v in model.items() if k.startswith(("ShaftElement_", "CouplingElement_"))]
    nn = max(e["n"] for e in shafts) + 2
    Ma, Ka, Mt, Kt = (np.zeros((nn, nn)) for _ in range(4))
    two = np.array([[2.0, 1.0], [1.0, 2.0]])
    spring = np.array([[1.0, -1.0], [-1.0, 1.0]])
    for e in shafts:
        ix = np.ix_([e["n"], e["n"] + 1], [e["n"], e["n"] + 1])
        if "m_l" in e:
            Ma[ix] += np.diag([e["m_l"], e["m_r"]])
            Mt[ix] += np.diag([e["Ip_l"], e["Ip_r"]])
            Ka[ix] += e["kt_z"] * spring
            Kt[ix] += e["kr_z"] * spring
            continue
        mat, L = e["material"], e["L"]
        Ae = (math.pi * (e["odl"]**2 - e["idl"]**2) + math.pi * (e["odr"]**2 - e["idr"]**2)) / 8
        Je = math.pi * (e["odl"]**4 - e["idl"]**4 + e["odr"]**4 - e["idr"]**4) / 64
        Ma[ix] += mat["rho"] * Ae * L / 6 * two
        Ka[ix] += mat["E"] * Ae / L * spring
        Mt[ix] += mat["rho"] * Je * L / 6 * two
        Kt[ix] += mat["G_s"] * Je / L * spring
    for k, e in model.items():
        if k.startswith("DiskElement_"):
            Ma[e["n"], e["n"]] += e["m"]
            Mt[e["n"], e["n"]] += e["Ip"]
        elif k.startswith(("BearingElement_", "SealElement_")):
            axis = e.get("frequency", e.get("speed"))
            for key, A in (("kzz", Ka), ("mzz", Ma)):
                v = e.get(key, [0.0])
                A[e["n"], e["n"]] += v[0] if axis is None else table_eval(axis, v, 0.0, e.get("interpolation", "pchip"))
    w = [np.sqrt(np.maximum(eigh(K_, M_)[0], 0.0)) for K_, M_ in ((Ka, Ma), (Kt, Mt))]
    return np.concatenate(w)


def modal_damping(model, M, K, ratios, default):
    """Section 4.5: ROSS's modal damping restricted to the lateral block (M, K at speed 0)."""
    w2, phi = eigh(K, M)
    w_lat = np.sqrt(np.maximum(w2, 0.0))
    one_rpm = math.pi / 30
    counted = sorted([(w, True, i) for i, w in enumerate(w_lat) if w >= one_rpm]
                     + [(w, False, -1) for w in axial_torsional_frequencies(model) if w >= one_rpm])
    xi = np.zeros(len(w_lat))
    for place, (w, lateral, i) in enumerate(counted):
        if lateral:
            xi[i] = ratios[place] if place < len(ratios) else default
    Mphi = M @ phi
    return Mphi @ np.diag(2 * xi * w_lat) @ Mphi.T


def lateral_modes(model, speed, n):
    M, C, K, G = assemble_lateral(model, speed)
    size = M.shape[0]
    A = np.block([[np.zeros((size, size)), np.eye(size)],
                  [np.linalg.solve(-M, K), np.linalg.solve(-M, C + speed * G)]])
    lam = np.linalg.eigvals(A)
    lam = lam[(np.abs(lam) > 1e-1) & (np.round(lam.imag, 10) > 0)]
    lam = lam[np.argsort(np.abs(lam))][:n]
    wn = np.abs(lam)
    zeta = -lam.real / wn
    return wn, lam.imag, 2 * np.pi * zeta / np.sqrt(1 - zeta**2)


# ---------------------------------------------------------------- checks
def rel_err(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(np.max(np.abs(b)), 1e-300)
    return float(np.max(np.abs(a - b)) / scale)


def main():
    worst = 0.0
    em = json.loads((FIX / "element_matrices.json").read_text())
    for name, e in em["elements"].items():
        p = e["properties"]
        mat = p["material"]
        M, K, G = shaft_lateral(p["L"], p["idl"], p["odl"], p["idr"], p["odr"], mat["rho"],
                                mat["E"], mat["G_s"], p["shear_effects"], p["rotary_inertia"],
                                p["gyroscopic"], p["shear_method_calc"])
        errs = [rel_err(M, e["M"]), rel_err(K, e["K"]), rel_err(G, e["G"]) if np.any(e["G"]) else 0.0]
        worst = max(worst, *errs)
        print(f"element {name:32s} M {errs[0]:.1e}  K {errs[1]:.1e}  G {errs[2]:.1e}")

    cyl = tomllib.loads((FIX / "cylindrical.toml").read_text())
    for key, o_d in (("DiskElement_Disk 0", 0.28), ("DiskElement_Disk 1", 0.35)):
        rho, w, i_d = 7810.0, 0.07, 0.05
        m = rho * math.pi * w * (o_d**2 - i_d**2) / 4
        Ip = m * (o_d**2 + i_d**2) / 8
        Id = Ip / 2 + m * w**2 / 12
        d = cyl[key]
        err = rel_err([m, Ip, Id], [d["m"], d["Ip"], d["Id"]])
        worst = max(worst, err)
        print(f"disk {key}: {err:.1e}")

    sd = tomllib.loads((FIX / "speed_dependent.toml").read_text())
    modes = json.loads((FIX / "speed_dependent.modes.json").read_text())
    terr = 0.0
    for entry in modes["speeds"]:
        w = entry["speed_rad_s"]
        for tag, coefs in entry["coefficients"].items():
            sec = next(v for k, v in sd.items() if isinstance(v, dict) and v.get("tag") == tag)
            axis = sec.get("frequency", sec.get("speed"))
            for c, ref in coefs.items():
                got = table_eval(axis, sec[c], w, sec.get("interpolation", "pchip"))
                terr = max(terr, abs(got - ref) / max(abs(ref), 1.0))
    worst = max(worst, terr)
    print(f"coefficient tables (pchip/linear/extrapolation): {terr:.1e}")

    mats = json.loads((FIX / "cylindrical.matrices.json").read_text())
    Mg, Cg, Kg, Gg = assemble_lateral(cyl, 0.0)
    errs = [rel_err(Mg, mats["M"]), rel_err(Kg, mats["K"]), rel_err(Gg, mats["G"])]
    worst = max(worst, *errs)
    print("global cylindrical M {:.1e}  K {:.1e}  G {:.1e}".format(*errs))

    mode_worst = 0.0
    for f in sorted(FIX.glob("*.modes.json")):
        data = json.loads(f.read_text())
        model = tomllib.loads((FIX / data["rotor"]).read_text())
        e_wn = e_ld = 0.0
        for entry in data["speeds"]:
            ref = entry["modes"]
            wn, wd, ld = lateral_modes(model, entry["speed_rad_s"], len(ref))
            e_wn = max(e_wn, rel_err(wn, [m["wn_rad_s"] for m in ref]),
                       rel_err(wd, [m["wd_rad_s"] for m in ref]))
            e_ld = max(e_ld, float(np.max(np.abs(ld - [m["log_dec"] for m in ref]))))
        mode_worst = max(mode_worst, e_wn)
        print(f"modes {data['rotor']:22s} wn/wd rel {e_wn:.1e}  log_dec abs {e_ld:.1e}")
    ok = worst < 1e-12 and mode_worst < 1e-9
    print("OK" if ok else "MISMATCH", f"(worst rel err {worst:.1e})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
