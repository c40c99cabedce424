"""A drop cut short by an error: the SimulationError carries the partial result, equal to what
`bbsim run` writes for the same drop (wall times aside)."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import bbsim
from conftest import RIG, cli_path, without_wall

# a contact far too soft for the rotor's weight (the softest plausible, 1e3 N/m, as in the core's
# tests/run_loop.rs) on journals of 5 mm: after the AMBs fail at 1 s the rotor sinks into both
# bearings and the run stops when it is deeper than the journal radius (at about 1.3 s)
SOFT = {
    "backup_bearings[0].stiffness": "1e3 N/m",
    "backup_bearings[1].stiffness": "1e3 N/m",
    "backup_bearings[0].journal_radius": "5 mm",
    "backup_bearings[1].journal_radius": "5 mm",
    "event.end_time": "1.5 s",
}


@pytest.fixture(scope="module")
def cut_short(tmp_path_factory):
    """(the SimulationError of bbsim.run, the CLI's output folder and its stderr)."""
    d = tmp_path_factory.mktemp("cut_short")
    sets = [a for k, v in SOFT.items() for a in ("--set", f'{k}="{v}"')]
    p = subprocess.run([cli_path(), "run", str(RIG), *sets, "--csv", "--out", str(d / "cli")], capture_output=True, text=True)
    assert p.returncode != 0, "the CLI ran the soft drop to its end: it no longer diverges"
    with pytest.raises(bbsim.SimulationError) as e:
        bbsim.run(bbsim.Model.load(RIG).with_set(SOFT))
    return e.value, d / "cli", p.stderr


def test_the_error_carries_the_summary_of_the_cli(cut_short):
    err, cli_out, stderr = cut_short
    r = err.result
    assert isinstance(r, bbsim.Result)
    want = json.loads((cli_out / "summary.json").read_text())
    assert "passed through the bearing" in want["error"]
    assert without_wall(r.summary) == without_wall(want)
    assert r.summary["error"] == r.error == want["error"]
    assert r.error in str(err) and r.error in stderr
    codes = [w["code"] for w in r.summary["warnings"]]
    assert "cut-short" in codes
    # the figures cover the span up to the stop, after the AMBs' failure at 1 s
    assert 1.0 < r.summary["simulated_s"] < 1.5


def test_the_partial_timeseries_ends_at_the_stop(cut_short):
    err, cli_out, _ = cut_short
    r = err.result
    ts = r.timeseries
    assert len(ts) == r.summary["solver"]["samples"] > 10_000
    # the samples up to the step before the one that went through the bearing
    last = ts["t_s"].iloc[-1]
    assert last <= r.summary["simulated_s"] < last + r.summary["solver"]["max_step_s"] + 1e-4
    assert np.isfinite(ts.to_numpy()).all()
    pytest.importorskip("pyarrow")
    import pandas as pd

    pd.testing.assert_frame_equal(ts, pd.read_parquet(cli_out / "timeseries.parquet"), check_exact=True)


def test_write_gives_the_cli_files_of_the_drop_cut_short(cut_short, tmp_path):
    err, cli_out, _ = cut_short
    r = err.result
    r.write(tmp_path / "py", csv=True)
    py = tmp_path / "py"
    for f in ["timeseries.parquet", "timeseries.csv", "orbit_bb1.png", "orbit_bb2.svg", "speeds.png", "contact_forces.png"]:
        assert (py / f).read_bytes() == (cli_out / f).read_bytes(), f
    a = json.loads((py / "summary.json").read_text())
    b = json.loads((cli_out / "summary.json").read_text())
    assert a == r.summary and without_wall(a) == without_wall(b)
    wall = lambda s: s.replace(f"{a['wall_s']:.2f} s", "").replace(f"{b['wall_s']:.2f} s", "")  # noqa: E731
    assert wall((py / "report.html").read_text()) == wall((cli_out / "report.html").read_text())


def test_a_drop_refused_before_it_starts_has_no_result():
    with pytest.raises(bbsim.SimulationError, match="event.end_time") as e:
        bbsim.run(bbsim.Model.thesis_rig().with_set({"event.end_time": "1000 s"}))
    assert e.value.result is None
    # a drop that ends is not an error
    r = bbsim.run(bbsim.Model.thesis_rig().with_set({"event.end_time": "1.05 s"}))
    assert r.error is None and "error" not in r.summary
