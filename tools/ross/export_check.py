#!/usr/bin/env python3
"""ROSS loads what `bbsim export-ross` writes: for each fixture, import it into bbsim, export it
back, load both files in ROSS and compare ROSS's own run_modal frequencies at 0, 500, 1500 and
2600 rad/s: the lateral modes (what bbsim models; they must agree to 1e-10) and, for
information, all of them (the export writes no axial or torsional terms of couplings, so a
rotor with couplings differs there).

    /work/rossenv/bin/python tools/ross/export_check.py --bbsim target/release/bbsim [fixture ...]
"""
import contextlib
import os
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np

with contextlib.redirect_stdout(open(os.devnull, "w")), contextlib.redirect_stderr(open(os.devnull, "w")):
    import ross as rs

ROOT = Path(__file__).resolve().parents[2]
FIX = ROOT / "crates/bbsim-core/tests/fixtures/ross"


def modes(rotor, speed):
    """ROSS's natural frequencies at `speed`, ascending, and which of them are lateral (most of
    the mode shape's |v|^2 on x, y, alpha, beta: local DOF 0, 1, 3, 4 of each node's 6) and
    flexible (at or above 1 rpm)."""
    m = rotor.run_modal(speed, num_modes=2 * rotor.ndof, sparse=False)
    order = np.argsort(m.wn)
    v = np.abs(np.asarray(m.evectors)[: rotor.ndof, :]) ** 2
    lateral_dof = np.isin(np.arange(rotor.ndof) % 6, [0, 1, 3, 4])
    share = v[lateral_dof].sum(axis=0) / np.maximum(v.sum(axis=0), 1e-300)
    wn = np.asarray(m.wn)[order]
    # rigid-body modes (below 1 rpm) are left out: their eigenvectors of a repeated zero
    # eigenvalue mix the blocks arbitrarily
    return wn, (share[order] > 0.5) & (wn >= np.pi / 30)


def distinct(w):
    """`w` (ascending) without exact repeats: ROSS lists its highest mode twice when the model
    has more free rigid-body modes (the export's couplings carry no axial or torsional
    stiffness), as its pairing of the state-space eigenvalues then runs one short."""
    return w[np.concatenate([[True], np.diff(w) > 1e-12 * np.abs(w[1:])])] if len(w) else w


def rel(wa, wb):
    wa, wb = distinct(wa), distinct(wb)
    k = min(len(wa), len(wb))
    if k == 0:
        return 0.0
    return float(np.max(np.abs(wa[:k] - wb[:k]) / np.maximum(wa[:k], 1.0)))


def main():
    args = sys.argv[1:]
    bbsim = args[args.index("--bbsim") + 1] if "--bbsim" in args else str(ROOT / "target/release/bbsim")
    names = [a for a in args if not a.startswith("--") and a != bbsim] or [
        "grid_tables", "added_mass", "axial_torque", "speed_dependent", "flags", "coupling"]
    warnings.simplefilter("ignore")
    tmp = Path(tempfile.mkdtemp())
    worst_all = 0.0
    for n in names:
        model, back = tmp / f"{n}.bbsim.toml", tmp / f"{n}.ross.toml"
        subprocess.run([bbsim, "import-ross", str(FIX / f"{n}.toml"), "-o", str(model)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        subprocess.run([bbsim, "export-ross", str(model), "-o", str(back)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        a, b = rs.Rotor.load(FIX / f"{n}.toml"), rs.Rotor.load(back)
        worst, worst_lat = 0.0, 0.0
        for s in [0.0, 500.0, 1500.0, 2600.0]:
            (wa, la), (wb, lb) = (modes(r, s) for r in (a, b))
            worst = max(worst, rel(wa, wb))
            worst_lat = max(worst_lat, rel(wa[la], wb[lb]))
        worst_all = max(worst_all, worst_lat)
        print(f"{n}: ROSS modes of the exported file vs the original: worst relative difference "
              f"{worst_lat:.1e} (lateral modes), {worst:.1e} (all modes, axial and torsional included)")
    return 0 if worst_all < 1e-10 else 1


if __name__ == "__main__":
    sys.exit(main())
