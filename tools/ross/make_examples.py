#!/usr/bin/env python3
"""Fixtures of every example rotor ROSS 3.1 ships, for bbsim's importer test suite.

For each example (rotor_example, compressor_example, rotor_example_6dof,
rotor_example_with_damping, the three AMB examples): Rotor.save() to
crates/bbsim-core/tests/fixtures/ross/examples/<name>.toml, reload, and write ROSS's lateral
run_modal results at a few speeds to <name>.modes.json (the selection of make_fixtures.py:
lateral modes by their mass-weighted energy; ROSS's axial and torsional modes are left out,
and counted in the file, because bbsim models neither).

    /work/rossenv/bin/python tools/ross/make_examples.py
"""

import os
import sys

if os.environ.get("PYTHONHASHSEED") != "0":
    env = dict(os.environ, PYTHONHASHSEED="0", OMP_NUM_THREADS="1",
               OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    os.execve(sys.executable, [sys.executable] + sys.argv, env)

import json  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import make_fixtures as mf  # noqa: E402  (ROSS imported quietly there)

rs = mf.rs
OUT = Path(__file__).resolve().parents[2] / "crates/bbsim-core/tests/fixtures/ross/examples"
SPEEDS = [0.0, 100.0, 500.0, 1000.0]


def examples():
    from ross.bearings.magnetic import amb_models as amb
    return {
        "rotor_example": rs.rotor_example,
        "compressor_example": rs.compressor_example,
        "rotor_example_6dof": rs.rotor_example_6dof,
        "rotor_example_with_damping": rs.rotor_example_with_damping,
        "rotor_example_amb_simple": amb.rotor_example_amb_simple,
        "rotor_example_amb_complex_controllers": amb.rotor_example_amb_complex_controllers,
        "rotor_example_amb_general_controllers": amb.rotor_example_amb_general_controllers,
    }


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    for name, build in examples().items():
        path = OUT / f"{name}.toml"
        path.unlink(missing_ok=True)
        with warnings.catch_warnings(), mf._quiet_fds():
            warnings.simplefilter("ignore")
            try:
                built = build()
                built.save(path)
                rotor = rs.Rotor.load(path)
            except Exception as e:  # noqa: BLE001  (an example ROSS cannot save or reload)
                print(f"{name}: ROSS cannot save/reload it: {type(e).__name__}: {e}")
                path.unlink(missing_ok=True)
                continue
        groups = mf.dof_groups(rotor)
        results, skipped = [], {}
        for s in SPEEDS:
            with mf._quiet_fds():
                modal = rotor.run_modal(s, num_modes=2 * rotor.ndof, sparse=False)
            kinds = [sh.mode_type for sh, wd in zip(modal.shapes, modal.wd) if wd > 0]
            skipped[str(s)] = {k: kinds.count(k) for k in ("Axial", "Torsional")}
            modes, n_disagree, rel = mf.modal_at(rotor, s, groups, n_keep=8)
            results.append(dict(speed_rad_s=float(s), modes=modes))
            print(f"{name} @ {s}: wn[:4] {[round(m['wn_rad_s'], 3) for m in modes[:4]]}, "
                  f"lateral-only rel {rel:.1e}, disagreements {n_disagree}")
        data = dict(mf.meta(), rotor=f"{name}.toml", example=f"ross.{build.__name__}()",
                    modal_call="Rotor.load(toml).run_modal(speed, num_modes=2*ndof, sparse=False)",
                    selection="lateral modes (as make_fixtures.py), wd > 0, sorted by wn, first 8",
                    not_modelled="ROSS's axial and torsional modes (bbsim is lateral, 4 DOF per node), "
                    "counted per speed in `axial_torsional_modes_left_out`",
                    axial_torsional_modes_left_out=skipped,
                    ndof_ross=int(rotor.ndof), speeds=results)
        (OUT / f"{name}.modes.json").write_text(json.dumps(data, indent=1) + "\n")


if __name__ == "__main__":
    main()
