#!/usr/bin/env python3
"""ROSS loads what `bbsim export-ross` writes: for each fixture, import it into bbsim, export it
back, load both files in ROSS and compare ROSS's own run_modal frequencies (all modes, axial and
torsional included) at 0, 500, 1500 and 2600 rad/s.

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


def main():
    args = sys.argv[1:]
    bbsim = args[args.index("--bbsim") + 1] if "--bbsim" in args else str(ROOT / "target/release/bbsim")
    names = [a for a in args if not a.startswith("--") and a != bbsim] or [
        "grid_tables", "added_mass", "axial_torque", "speed_dependent", "flags"]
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
        worst = 0.0
        for s in [0.0, 500.0, 1500.0, 2600.0]:
            wa = np.sort(a.run_modal(s, num_modes=2 * a.ndof, sparse=False).wn)
            wb = np.sort(b.run_modal(s, num_modes=2 * b.ndof, sparse=False).wn)
            k = min(len(wa), len(wb))
            worst = max(worst, float(np.max(np.abs(wa[:k] - wb[:k]) / np.maximum(wa[:k], 1.0))))
        worst_all = max(worst_all, worst)
        print(f"{n}: ROSS modes of the exported file vs the original: worst relative difference {worst:.1e}")
    return 0 if worst_all < 1e-10 else 1


if __name__ == "__main__":
    sys.exit(main())
