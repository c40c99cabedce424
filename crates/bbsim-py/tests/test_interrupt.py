"""Ctrl-C (KeyboardInterrupt) stops a drop and a local sweep soon after it arrives; the sweep's
journal stays valid, and resuming it gives the results of an uninterrupted sweep."""

from __future__ import annotations

import _thread
import threading
import time

import pytest

import bbsim
from conftest import journal
from test_sweep import same_as_cli

# at the rig's 5–20× real time, 10 minutes simulated take 30 s of wall time or more; the
# interrupt comes after half a second
LONG = {"event.end_time": "600 s", "solver.sample_rate": "1 kHz"}


def interrupt_when(condition, timeout: float = 300.0) -> threading.Thread:
    """A thread that sends this process's main thread a Ctrl-C (as the terminal would) once
    `condition()` holds."""

    def watch() -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if condition():
                _thread.interrupt_main()
                return
            time.sleep(0.005)

    t = threading.Thread(target=watch, daemon=True)
    t.start()
    return t


def test_ctrl_c_stops_a_drop():
    m = bbsim.Model.thesis_rig().with_set(LONG)
    start = time.monotonic()
    sent = []
    watcher = interrupt_when(lambda: time.monotonic() - start > 0.5 and not sent.append(time.monotonic()))
    with pytest.raises(KeyboardInterrupt):
        bbsim.run(m)
    stopped = time.monotonic()
    watcher.join()
    assert sent, "the interrupt was not sent"
    # generous: the drop would run for tens of seconds more
    assert stopped - sent[0] < 10.0, stopped - sent[0]


def test_ctrl_c_stops_a_drop_with_a_progress_callback():
    """The callback sees where the drop stood: far from its end when the interrupt stopped it."""
    m = bbsim.Model.thesis_rig().with_set(LONG)
    seen = []
    start = time.monotonic()
    watcher = interrupt_when(lambda: time.monotonic() - start > 0.5)
    with pytest.raises(KeyboardInterrupt):
        bbsim.run(m, progress=lambda t, rpm: seen.append(t))
    watcher.join()
    assert seen and seen[-1] < 300.0, seen[-1:]
    # the next drop runs as usual
    r = bbsim.run(bbsim.Model.thesis_rig().with_set({"event.end_time": "1.05 s"}))
    assert r.summary["simulated_s"] == pytest.approx(1.05)


def test_ctrl_c_stops_a_local_sweep_and_resume_completes_it(cli_sweep, tmp_path):
    f, cli_out = cli_sweep
    out = tmp_path / "out"
    jpath = out / "runs.jsonl"
    ticks = []
    # one job: the runs one after the other; the interrupt once the first is journalled
    watcher = interrupt_when(lambda: jpath.exists() and jpath.read_text().count("\n") >= 1)
    with pytest.raises(KeyboardInterrupt):
        bbsim.sweep(f, out, jobs=1, progress=lambda done, total: ticks.append(done))
    watcher.join()
    text = jpath.read_text()
    assert text.endswith("\n")
    before = journal(jpath)
    # stopped before the end: the run in progress was not journalled
    assert 1 <= len(before) < 4, len(before)
    # a tick per journalled run (the last may be where the KeyboardInterrupt came up instead)
    assert ticks == list(range(1, len(ticks) + 1)) and len(before) - 1 <= len(ticks) <= len(before)
    assert not (out / "results.csv").exists()
    df = bbsim.sweep(f, out, jobs=1, resume=True)
    lines = journal(jpath)
    assert sorted(l["run"] for l in lines) == [0, 1, 2, 3]
    assert lines[: len(before)] == before
    assert list(df["run"]) == [0, 1, 2, 3]
    same_as_cli(out, cli_out)
