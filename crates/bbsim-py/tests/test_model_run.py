"""Model, check, run, summary, timeseries, write, modes and analyze against the CLI."""

from __future__ import annotations

import json
import threading
import time

import numpy as np
import pandas as pd
import pytest

import bbsim
from conftest import REPO, RIG, SHORT, SHORT_SET, cli, without_wall


def test_load_thesis_rig_and_overrides():
    m = bbsim.Model.load(RIG)
    assert m.name == bbsim.Model.thesis_rig().name
    m2 = m.with_set({"event.drop_speed": "5547 rpm", "backup_bearings[0].friction": 0.3})
    assert m2.sets == ['event.drop_speed=5547 rpm', "backup_bearings[0].friction=0.3"]
    assert m.sets == []
    assert 'drop_speed = "5547 rpm"' in m2.toml
    assert "friction = 0.3" in m2.toml


def test_model_errors_name_the_key():
    m = bbsim.Model.thesis_rig()
    with pytest.raises(bbsim.ModelError) as e:
        m.with_set({"backup_bearings[0].friction": -1.0})
    assert e.value.key == "backup_bearings[0].friction"
    assert "-1" in (e.value.value or "")
    assert e.value.message
    assert isinstance(e.value, ValueError)
    assert e.value.errors[0]["key"] == "backup_bearings[0].friction"
    # a path that cannot be set names the key too
    with pytest.raises(bbsim.ModelError) as e:
        m.with_set({"backup_bearings[9].friction": 0.2})
    assert e.value.key == "backup_bearings[9].friction"
    # a value of the wrong Python type
    with pytest.raises(bbsim.ModelError) as e:
        m.with_set({"event.drop_speed": {"a": 1}})
    assert e.value.key == "event.drop_speed"
    with pytest.raises(OSError):
        bbsim.Model.load(REPO / "no-such-model.toml")


def test_check_is_the_cli_summary():
    # the same label (the path as given); the CLI prints the warnings on stderr, Python after
    # the summary
    p = cli("check", str(RIG))
    m = bbsim.Model.load(str(RIG))
    assert m.check() == p.stdout + p.stderr
    assert m.check().startswith(f"{RIG}: valid\n")


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    """(Python result, its written folder, the CLI's folder) of the same short drop."""
    d = tmp_path_factory.mktemp("run")
    cli("run", str(RIG), "--set", SHORT_SET[0], "--csv", "--out", str(d / "cli"))
    r = bbsim.run(bbsim.Model.load(RIG).with_set(SHORT))
    r.write(d / "py", csv=True)
    return r, d / "py", d / "cli"


def test_run_write_gives_the_cli_files(short_run):
    r, py, cli_out = short_run
    for f in ["timeseries.parquet", "timeseries.csv", "orbit_bb1.png", "orbit_bb2.svg", "speeds.png", "contact_forces.png"]:
        assert (py / f).read_bytes() == (cli_out / f).read_bytes(), f
    a = json.loads((py / "summary.json").read_text())
    b = json.loads((cli_out / "summary.json").read_text())
    assert without_wall(a) == without_wall(b)
    # report.html: the same page but for the wall time
    wall = lambda s: s.replace(f"{a['wall_s']:.2f} s", "").replace(f"{b['wall_s']:.2f} s", "")  # noqa: E731
    assert wall((py / "report.html").read_text()) == wall((cli_out / "report.html").read_text())


def test_summary_is_summary_json(short_run):
    r, py, cli_out = short_run
    assert r.summary == json.loads((py / "summary.json").read_text())
    assert without_wall(r.summary) == without_wall(json.loads((cli_out / "summary.json").read_text()))
    assert r.summary["wall_s"] == r.wall_s


def test_timeseries_is_the_parquet(short_run):
    pytest.importorskip("pyarrow")
    r, _, cli_out = short_run
    ts = r.timeseries
    on_disk = pd.read_parquet(cli_out / "timeseries.parquet")
    assert list(ts.columns) == list(on_disk.columns) == r.channels
    assert len(ts) == r.summary["solver"]["samples"]
    pd.testing.assert_frame_equal(ts, on_disk, check_exact=True)


def test_run_releases_the_gil():
    """While a drop runs on another thread, this one keeps running Python code: with the GIL
    held for the whole drop the loop would not turn until the drop ended."""
    m = bbsim.Model.thesis_rig().with_set(SHORT)
    done = threading.Event()
    t = threading.Thread(target=lambda: (bbsim.run(m), done.set()))
    turns_while_running = 0
    t.start()
    time.sleep(0.05)
    while not done.is_set():
        turns_while_running += 1
        time.sleep(0.001)
    t.join()
    assert turns_while_running > 20


def test_progress_callback_and_bar():
    m = bbsim.Model.thesis_rig().with_set(SHORT)
    seen = []
    bbsim.run(m, progress=lambda t, rpm: seen.append((t, rpm)))
    assert len(seen) > 50
    ts = [t for t, _ in seen]
    assert ts == sorted(ts) and 1.25 < ts[-1] <= 1.3
    assert all(3000 < rpm < 4200 for _, rpm in seen)
    pytest.importorskip("tqdm")
    bbsim.run(m, progress=True)
    with pytest.raises(TypeError):
        bbsim.run(m, progress="yes")
    # an exception in the callback reaches the caller
    with pytest.raises(ZeroDivisionError):
        bbsim.run(m, progress=lambda t, rpm: 1 / 0)


def test_a_refused_drop_says_why():
    m = bbsim.Model.thesis_rig().with_set({"event.end_time": "1000 s"})
    with pytest.raises(RuntimeError, match="event.end_time"):
        bbsim.run(m)


def test_modes_are_the_cli_json():
    m = bbsim.Model.load(RIG)
    df = bbsim.modes(m, speeds=["0 rpm", "4119 rpm"])
    doc = json.loads(cli("modes", str(RIG), "--speed", "0 rpm", "--speed", "4119 rpm", "--json").stdout)
    rows = [(s["speed_rpm"], i + 1, mode) for s in doc["speeds"] for i, mode in enumerate(s["modes"])]
    assert len(df) == len(rows) == 24
    for (_, row), (rpm, k, mode) in zip(df.iterrows(), rows):
        assert row["speed_rpm"] == rpm and row["mode"] == k
        for key, v in mode.items():
            if v is None:
                assert pd.isna(row[key]), key
            else:
                assert row[key] == v, key
    # a float is rad/s
    df2 = bbsim.modes(m, speeds=[4119 * 2 * np.pi / 60])
    assert df2["natural_frequency_hz"].tolist() == pytest.approx(df.iloc[12:]["natural_frequency_hz"].tolist(), rel=1e-9)
    with pytest.raises(bbsim.ModelError) as e:
        bbsim.modes(m, speeds=["fast"])
    assert e.value.key == "speeds[0]"


def test_analyze_arrays_are_the_cli_record(short_run, tmp_path):
    r, _, _ = short_run
    ts = r.timeseries
    rec = pd.DataFrame({"t_s": ts["t_s"], "x_m": ts["bb1_x_m"], "y_m": ts["bb1_y_m"]})
    f = tmp_path / "rec.csv"
    # 17 significant digits: the CLI reads back the same doubles
    rec.to_csv(f, index=False, float_format="%.17g")
    back = rec
    doc = json.loads(cli("analyze", str(f), "--clearance", "290 um", "--spin", "cw", "--from", "1 s", "--json").stdout)
    want = doc["files"][0]
    got = bbsim.analyze(
        back["x_m"].to_numpy(), back["y_m"].to_numpy(), t=back["t_s"].to_numpy(), clearance="290 um", spin="cw", start="1 s"
    )
    assert got["path"] is None
    want["path"] = None
    assert got == want
    # SI floats are the same quantities
    a = bbsim.analyze(back["x_m"], back["y_m"], t=back["t_s"], clearance=0.00029, spin="cw", start=1.0)
    b = bbsim.analyze(back["x_m"], back["y_m"], t=back["t_s"], clearance="0.00029 m", spin="cw", start="1 s")
    assert a == b


def test_analyze_refuses_bad_arrays():
    x = np.zeros(100)
    with pytest.raises(ValueError, match="y: 99 values"):
        bbsim.analyze(x, np.zeros(99), fs=10_000, clearance="290 um")
    y = np.zeros(100)
    y[7] = np.nan
    with pytest.raises(ValueError, match=r"y\[7\] = NaN"):
        bbsim.analyze(x, y, fs=10_000, clearance="290 um")
    with pytest.raises(ValueError, match="t or fs"):
        bbsim.analyze(x, x, clearance="290 um")
    t = np.arange(100) / 1e4
    t[50] = t[49]
    with pytest.raises(ValueError, match=r"t\[50\]"):
        bbsim.analyze(x, x, t=t, clearance="290 um")
    with pytest.raises(bbsim.ModelError) as e:
        bbsim.analyze(x, x, fs=10_000, clearance="290 um", spin="left")
    assert e.value.key == "spin"
    with pytest.raises(bbsim.ModelError) as e:
        bbsim.analyze(x, x, fs=10_000, clearance="290 kg")
    assert e.value.key == "clearance"


def test_the_result_in_a_notebook(short_run):
    """Issue 26, part 5: the Result's HTML (summary, badges, an inline orbit per bearing), its
    full spectrum (the core's, as `bbsim run` draws it: a forward whirl of the rig, which
    turns clockwise, at positive frequencies), and the matplotlib figures."""
    r, py, _ = short_run
    h = r._repr_html_()
    assert "bbsim drop" in h and h.count("<svg") == len(r.summary["bearings"])
    assert all(b["name"] in h for b in r.summary["bearings"])
    s = r.full_spectrum("bb1")
    assert s["amplitude"].shape == (len(s["times"]), len(s["frequencies"]))
    assert s["window"] == "Hann" and s["resolution_hz"] == pytest.approx(s["sample_rate_hz"] / s["segment"])
    assert (s["running_hz"] > 0).all()
    with pytest.raises(ValueError, match="bearing 'bb9'"):
        r.full_spectrum("bb9")
    plt = pytest.importorskip("matplotlib.pyplot")
    for fig in [r.plot_orbit("bb1"), r.plot_full_spectrum("bb1"), r.plot_speeds()]:
        assert fig.axes
        plt.close(fig)
    # the files of run: the full spectrum and the small multiples too
    assert (py / "full_spectrum_bb1.png").exists() and (py / "orbit_spans_bb2.svg").exists()
