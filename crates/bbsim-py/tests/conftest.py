"""Shared helpers of the bbsim Python tests: the repository, the `bbsim` CLI to compare with,
and short drops of the thesis rig (0.3 s after the AMBs fail) so that each test takes seconds."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]
RIG = REPO / "examples" / "thesis_rig.toml"
# a short drop: the AMBs fail at 1 s, the drop ends at 1.3 s
SHORT = {"event.end_time": "1.3 s"}
SHORT_SET = ['event.end_time="1.3 s"']


def cli_path() -> str:
    """The `bbsim` program the tests compare with: $BBSIM_BIN, or the workspace's release (then
    debug) build, or `bbsim` on PATH. The comparisons are the point of these tests: no CLI is a
    failure, not a skip."""
    env = os.environ.get("BBSIM_BIN")
    if env:
        return env
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    for p in [target / "release" / "bbsim", target / "debug" / "bbsim"]:
        if p.exists():
            return str(p)
    found = shutil.which("bbsim")
    if found:
        return found
    raise RuntimeError(
        "no bbsim CLI to compare with: set BBSIM_BIN, or build it (cargo build --release -p bbsim-cli)"
    )


def cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Runs the CLI; fails the test with its stderr if it fails."""
    p = subprocess.run([cli_path(), *args], capture_output=True, text=True, cwd=cwd or REPO)
    assert p.returncode == 0, f"bbsim {' '.join(args)} failed:\n{p.stderr}"
    return p


def without_wall(doc):
    """A summary (or journal line) without its wall-time fields (and a journal line's checksum,
    which covers its wall time)."""
    if isinstance(doc, dict):
        return {k: without_wall(v) for k, v in doc.items() if k not in ("wall_s", "crc32")}
    if isinstance(doc, list):
        return [without_wall(v) for v in doc]
    return doc


def journal(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def write_sweep(dir: Path, runs: int = 4) -> Path:
    """A small sweep of short drops: the friction of both bearings by `runs` factors, on a base
    model that is the thesis rig with the short end time."""
    import bbsim

    dir.mkdir(parents=True, exist_ok=True)
    (dir / "base.toml").write_text(bbsim.Model.load(RIG).with_set(SHORT).toml)
    factors = ", ".join(str(0.5 + 0.25 * i) for i in range(runs))
    f = dir / "sweep.toml"
    f.write_text(
        "version = 1\n"
        'name = "test friction"\n'
        'base = "base.toml"\n'
        "[[axes]]\n"
        'keys = ["backup_bearings[0].friction", "backup_bearings[1].friction"]\n'
        'name = "friction factor"\n'
        f"factors = [{factors}]\n"
    )
    return f


def results_without_wall(path: Path) -> str:
    """results.csv with its wall_s column dropped, as text (the numbers as written)."""
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    i = header.index("wall_s")
    return "\n".join(",".join(c for j, c in enumerate(line.split(",")) if j != i) for line in lines)


@pytest.fixture(scope="session")
def cli_sweep(tmp_path_factory) -> tuple[Path, Path]:
    """(sweep file, the CLI's output folder) of the small sweep, run once per session."""
    d = tmp_path_factory.mktemp("cli_sweep")
    f = write_sweep(d / "in")
    cli("sweep", str(f), "--out", str(d / "out"))
    return f, d / "out"
