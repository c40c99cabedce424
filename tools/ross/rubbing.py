#!/usr/bin/env python3
"""ROSS's rubbing case (ross/tests/test_rubbing.py) beside bbsim's examples/ross/rubbing.toml.

The rotor of test_rubbing.py (33 elements, 34 nodes, 204 DOF; disks at nodes 12 and 24,
bearings at 4 and 31), rub at node 12: gap 79.5 um, 1.1e6 N/m, 40 N*s/m, mu 0.3, 1200 r/min,
5e-4 kg*m unbalance at node 12 (phase -90 deg), no gravity.

Usage (ROSS 3.1 and 3.2 need Python >= 3.13; the venv lives outside the repo; on the project's
machine pyenv has one: `/root/.pyenv/versions/3.13.0/bin/python -m venv /work/rossenv &&
/work/rossenv/bin/pip install ross-rotordynamics`, which installed ROSS 3.2.0 on 2026-12-25;
the fixtures below were written by ROSS 3.1.0; 3.2.0 reproduces rubbing.json to the bit):

    /work/rossenv/bin/python tools/ross/rubbing.py fixture   # writes the fixtures below
    /work/rossenv/bin/python tools/ross/rubbing.py bench --bbsim target/release/bbsim --save /tmp/ross_full.csv

`fixture` writes to crates/bbsim-core/tests/fixtures/ross/:
    rubbing_rotor.toml     the rotor, Rotor.save() (imported into examples/ross/rubbing.toml)
    rubbing.json           ROSS's full-model Newmark response (dt 1e-5) at node 12: the first
                           contact time and x, y every 0.1 ms up to it
`law` runs ROSS's full model with bbsim's contact law in place of ROSS's
(`Rubbing.compute_rubbing_force` replaced: Fn = max(0, k*pen + c*pen_rate) along the normal,
friction mu*Fn against the slip of the surface along the tangent, bbsim's regularised sign),
at dt 1e-5 and 5e-6, and prints the RMS difference from bbsim's record after the first contact:
    /work/rossenv/bin/python tools/ross/rubbing.py law --bbsim target/release/bbsim
`bench` runs ROSS's full model (Newmark, dt 1e-5, 0.5 s) and its pseudo-modal model (12 modes,
dt 1e-4 as test_rubbing.py), interleaved, and prints the best of 3 solve times.
"""

import os
import sys

if os.environ.get("PYTHONHASHSEED") != "0":
    env = dict(os.environ, PYTHONHASHSEED="0", OMP_NUM_THREADS="1",
               OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    os.execve(sys.executable, [sys.executable] + sys.argv, env)

import contextlib  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

with contextlib.redirect_stdout(open(os.devnull, "w")), contextlib.redirect_stderr(open(os.devnull, "w")):
    import ross as rs  # noqa: E402
    from ross import Q_  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
FIX = ROOT / "crates/bbsim-core/tests/fixtures/ross"
GAP, K, C, MU, NODE = 7.95e-5, 1.1e6, 40.0, 0.3, 12
SPEED_RPM, END = 1200.0, 0.5


def rotor():
    """The rotor of test_rubbing.py, verbatim."""
    steel2 = rs.Material(name="Steel", rho=7850, E=2.17e11, Poisson=0.2992610837438423)
    L = np.array([
        0, 25, 64, 104, 124, 143, 175, 207, 239, 271,
        303, 335, 345, 355, 380, 408, 436, 466, 496, 526,
        556, 586, 614, 647, 657, 667, 702, 737, 772, 807,
        842, 862, 881, 914]) / 1000
    L = [L[i] - L[i - 1] for i in range(1, len(L))]
    shaft = [rs.ShaftElement(l, 0, 0.019, material=steel2, alpha=8.0501, beta=1.0e-5) for l in L]
    Id, Ip = 0.003844540885417, 0.007513248437500
    disks = [rs.DiskElement(n=12, m=2.6375, Id=Id, Ip=Ip), rs.DiskElement(n=24, m=2.6375, Id=Id, Ip=Ip)]
    b0 = rs.BearingElement(n=4, kxx=4.40e5, kyy=4.6114e5, kzz=0, cxx=27.4, cyy=2.505, czz=0)
    b1 = rs.BearingElement(n=31, kxx=9.50e5, kyy=1.09e8, kzz=0, cxx=50.4, cyy=100.4553, czz=0)
    return rs.Rotor(shaft, disks, [b0, b1])


def run(r, dt, end, **kw):
    """ROSS's run_rubbing as test_rubbing.py calls it; returns (t, x, y at NODE, solve seconds)."""
    t = np.arange(0, end, dt)
    with contextlib.redirect_stdout(open(os.devnull, "w")):
        t0 = time.perf_counter()
        res = r.run_rubbing(
            unbalance_magnitude=[5e-4, 0], unbalance_phase=Q_([-90.0, 0.0], "degrees"),
            node=[12, 24], n=NODE, distance=GAP, contact_stiffness=K, contact_damping=C,
            friction_coeff=MU, speed=Q_(SPEED_RPM, "RPM"), t=t, **kw)
        wall = time.perf_counter() - t0
    dof = NODE * r.number_dof
    return t, res.yout[:, dof], res.yout[:, dof + 1], wall


def fixture():
    r = rotor()
    r.save(FIX / "rubbing_rotor.toml")
    # the full model, Newmark, dt 1e-5, to just past the first contact
    t, x, y, _ = run(r, 1e-5, 0.03)
    rad = np.hypot(x, y)
    k = int(np.argmax(rad >= GAP))
    assert rad[k] >= GAP, "no contact in the first 30 ms"
    # first contact between samples k-1 and k (linear in the radius)
    tc = t[k - 1] + (GAP - rad[k - 1]) / (rad[k] - rad[k - 1]) * (t[k] - t[k - 1])
    keep = [i for i in range(0, k, 10)]  # every 0.1 ms, before the contact
    out = {
        "source": "tools/ross/rubbing.py fixture: ROSS %s run_rubbing, full model, Newmark dt 1e-5" % rs.__version__,
        "node": NODE, "gap_m": GAP, "speed_rpm": SPEED_RPM,
        "first_contact_s": tc,
        "t_s": [float(t[i]) for i in keep],
        "x_m": [float(x[i]) for i in keep],
        "y_m": [float(y[i]) for i in keep],
    }
    (FIX / "rubbing.json").write_text(json.dumps(out, indent=1) + "\n")
    print("first contact %.6f s; %d pre-contact samples; peak %.3e m" % (tc, len(keep), rad[:k].max()))


def bench():
    """Best of 3, interleaved: ROSS full, ROSS pseudo-modal, then (with --bbsim PATH) the whole
    `bbsim run examples/ross/rubbing.toml --no-plots` process. With --save CSV the full model's
    node-12 response (t, x, y) is written for docs/ross-rubbing.md's comparison."""
    args = sys.argv[2:]
    bbsim = args[args.index("--bbsim") + 1] if "--bbsim" in args else None
    save = args[args.index("--save") + 1] if "--save" in args else None
    r = rotor()
    best = {"full": [], "modal": [], "bbsim": []}
    for i in range(3):
        t, x, y, wall = run(r, 1e-5, END)
        best["full"].append(wall)
        if save and i == 0:
            np.savetxt(save, np.column_stack([t, x, y]), delimiter=",", header="t_s,x_m,y_m", comments="")
        best["modal"].append(run(r, 1e-4, END, model_reduction={"num_modes": 12})[3])
        if bbsim:
            import subprocess
            t0 = time.perf_counter()
            subprocess.run([bbsim, "run", str(ROOT / "examples/ross/rubbing.toml"), "--no-plots", "--out",
                            "/tmp/bbsim_rubbing_bench"], check=True, stdout=subprocess.DEVNULL)
            best["bbsim"].append(time.perf_counter() - t0)
        print("run %d: " % (i + 1) + ", ".join("%s %.3f s" % (k, v[-1]) for k, v in best.items() if v), flush=True)
    print("best of 3: " + ", ".join("%s %.3f s" % (k, min(v)) for k, v in best.items() if v))


def smooth_sign(v, v_reg):
    """bbsim's regularised sign (contact.rs `smooth_sign`): x(15 - 10x^2 + 3x^4)/8, x clamped."""
    x = min(1.0, max(-1.0, v / v_reg))
    return x * (1.875 + x * x * (-1.25 + 0.375 * x * x))


def bbsim_law(self, y, ydot, ang_speed):
    """bbsim's contact law (contact.rs `contact_forces`, race locked) on ROSS's element DOF."""
    F = np.zeros_like(y)
    s = float(np.hypot(y[0], y[1]))
    pen = s - self.delta
    if pen <= 0.0:
        return F
    n = np.array([y[0], y[1]]) / s
    t = np.array([-n[1], n[0]])
    rate = ydot[0] * n[0] + ydot[1] * n[1]
    fn = max(0.0, self.contact_stiffness * pen + self.contact_damping * rate)
    v_slip = ydot[0] * t[0] + ydot[1] * t[1] + ang_speed * self.shaft_elem.odl / 2
    ft = -self.friction_coeff * fn * smooth_sign(v_slip, 1e-2)
    F[0] = -fn * n[0] + ft * t[0]
    F[1] = -fn * n[1] + ft * t[1]
    return F


def law():
    """ROSS's integrator with bbsim's contact law, against bbsim's record (RMS over the record
    from the first contact to the end, of ROSS's RMS, x and y)."""
    import subprocess
    import csv
    args = sys.argv[2:]
    bbsim = args[args.index("--bbsim") + 1]
    out = "/tmp/bbsim_rubbing_law"
    subprocess.run([bbsim, "run", str(ROOT / "examples/ross/rubbing.toml"), "--no-plots", "--csv", "--out", out],
                   check=True, stdout=subprocess.DEVNULL)
    with open(out + "/timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    tb = np.array([float(r["t_s"]) for r in rows])
    xb = np.array([float(r["rub_x_m"]) for r in rows])
    yb = np.array([float(r["rub_y_m"]) for r in rows])
    first = tb[np.argmax(np.array([float(r["rub_contact"]) for r in rows]) > 0)]
    from ross.faults.rubbing import Rubbing
    Rubbing.compute_rubbing_force = bbsim_law
    r = rotor()
    for dt in (1e-5, 5e-6):
        t, x, y, wall = run(r, dt, END)
        keep = tb >= first
        xr, yr = np.interp(tb[keep], t, x), np.interp(tb[keep], t, y)
        rms = lambda a: float(np.sqrt(np.mean(a * a)))  # noqa: E731
        print("dt %.0e: first bbsim contact %.4f s; RMS difference after it: x %.2f %%, y %.2f %% "
              "(of ROSS's RMS); ROSS solve %.1f s" % (
                  dt, first, 100 * rms(xb[keep] - xr) / rms(xr), 100 * rms(yb[keep] - yr) / rms(yr), wall),
              flush=True)


if __name__ == "__main__":
    {"fixture": fixture, "bench": bench, "law": law}[sys.argv[1] if len(sys.argv) > 1 else "fixture"]()
