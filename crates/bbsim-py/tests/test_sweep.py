"""bbsim.sweep: local and over Dask, equal to `bbsim sweep` (wall times aside); a client
killed halfway resumes without losing or repeating a run."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import bbsim
from conftest import journal, results_without_wall, without_wall, write_sweep


def same_as_cli(py_out: Path, cli_out: Path) -> None:
    assert results_without_wall(py_out / "results.csv") == results_without_wall(cli_out / "results.csv")
    by_run = lambda d: {l["run"]: without_wall(l) for l in journal(d / "runs.jsonl")}  # noqa: E731
    assert by_run(py_out) == by_run(cli_out)
    assert (py_out / "sweep.json").read_text().replace(str(py_out), "") == (cli_out / "sweep.json").read_text().replace(
        str(cli_out), ""
    )
    assert sorted(p.name for p in (py_out / "plots").iterdir()) == sorted(p.name for p in (cli_out / "plots").iterdir())


def test_sweep_local_is_the_cli_sweep(cli_sweep, tmp_path):
    f, cli_out = cli_sweep
    ticks = []
    df = bbsim.sweep(f, tmp_path / "out", jobs=2, progress=lambda done, total: ticks.append((done, total)))
    same_as_cli(tmp_path / "out", cli_out)
    assert ticks == [(1, 4), (2, 4), (3, 4), (4, 4)]
    assert list(df["run"]) == [0, 1, 2, 3] and set(df["status"]) == {"ok"}
    # the folder holds a sweep: again only with resume, and then nothing is left to run
    with pytest.raises(RuntimeError, match="resume"):
        bbsim.sweep(f, tmp_path / "out")
    again = bbsim.sweep(f, tmp_path / "out", resume=True)
    assert len(journal(tmp_path / "out" / "runs.jsonl")) == 4
    assert again.drop(columns="wall_s").equals(df.drop(columns="wall_s"))


def test_sweep_file_errors_are_reported(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('version = 1\nname = "bad"\nbase = "thesis_rig"\n[[axes]]\nkey = "event.nope"\nvalues = [1]\n')
    with pytest.raises(Exception, match="bad.toml"):
        bbsim.sweep(f, tmp_path / "out")


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        yield c


def test_sweep_on_dask_is_the_cli_sweep(cli_sweep, cluster, tmp_path):
    from dask.distributed import Client

    f, cli_out = cli_sweep
    with Client(cluster) as client:
        df = bbsim.sweep(f, tmp_path / "out", client=client)
        # both workers ran runs: the tasks went to the cluster, not to this process
        assert len(client.scheduler_info()["workers"]) == 2
    same_as_cli(tmp_path / "out", cli_out)
    assert list(df["run"]) == [0, 1, 2, 3]


def test_campaigns_on_dask_are_the_cli_sweep(cluster, tmp_path):
    """A sweep over a campaign's interval: each run a campaign (issue 24), as Dask tasks, the
    same results as `bbsim sweep`."""
    from dask.distributed import Client

    from conftest import RIG, SHORT, cli

    d = tmp_path / "in"
    d.mkdir()
    base = bbsim.Model.load(RIG).with_set(SHORT).with_set({"backup_bearings[0].thermal": '"thesis"'}).toml
    (d / "base.toml").write_text(base + "\n[campaign]\ndrops = 2\n")
    f = d / "sweep.toml"
    f.write_text(
        'version = 1\nname = "campaigns"\nbase = "base.toml"\n[[axes]]\nkeys = ["campaign.interval"]\nvalues = ["60 s", "600 s"]\n'
    )
    cli("sweep", str(f), "--out", str(tmp_path / "cli"))
    with Client(cluster) as client:
        df = bbsim.sweep(f, tmp_path / "out", client=client)
    same_as_cli(tmp_path / "out", tmp_path / "cli")
    assert list(df["campaign_drops_run"]) == [2, 2]
    assert df["bb1_campaign_max_race_temp_c"][0] > df["bb1_campaign_max_race_temp_c"][1]


CLIENT_SCRIPT = textwrap.dedent(
    """
    import sys
    from dask.distributed import Client, LocalCluster
    import bbsim

    if __name__ == "__main__":
        file, out, resume = sys.argv[1], sys.argv[2], sys.argv[3] == "resume"
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
            with Client(cluster) as client:
                bbsim.sweep(file, out, client=client, resume=resume)
    """
)


def test_dask_client_killed_halfway_resumes_without_loss_or_repeat(tmp_path):
    pytest.importorskip("dask.distributed")
    runs = 8
    f = write_sweep(tmp_path / "in", runs=runs)
    out = tmp_path / "out"
    script = tmp_path / "client.py"
    script.write_text(CLIENT_SCRIPT)
    # the client and its cluster in a process group of their own, killed together
    p = subprocess.Popen([sys.executable, str(script), str(f), str(out), "new"], start_new_session=True)
    jpath = out / "runs.jsonl"
    deadline = time.time() + 300
    while time.time() < deadline and p.poll() is None:
        if jpath.exists() and len(jpath.read_text().splitlines()) >= 2:
            break
        time.sleep(0.02)
    assert p.poll() is None, "the sweep ended before it could be killed"
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    # the complete lines (a line cut by the kill is dropped on resume)
    text = jpath.read_text()
    complete = text if text.endswith("\n") else text[: text.rfind("\n") + 1]
    before = [json.loads(line) for line in complete.splitlines()]
    assert 2 <= len(before) < runs, len(before)
    assert not (out / "results.csv").exists()
    # resume in a new client: the runs recorded are not run again
    r = subprocess.run([sys.executable, str(script), str(f), str(out), "resume"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    lines = journal(jpath)
    ids = [l["run"] for l in lines]
    assert sorted(ids) == list(range(runs)), ids
    # the lines written before the kill are kept as they were
    assert lines[: len(before)] == before
    # and the results are the CLI's
    cli_out = tmp_path / "cli"
    from conftest import cli

    cli("sweep", str(f), "--out", str(cli_out))
    same_as_cli(out, cli_out)


def test_sweep_on_a_jobqueue_cluster_is_the_cli_sweep(cli_sweep, tmp_path):
    """The route of the README's SLURMCluster without Slurm: dask-jobqueue's local job queue
    writes each job's script and starts its workers from it, as sbatch would; 2 jobs of one
    single-threaded worker each."""
    from dask.distributed import Client
    from dask_jobqueue.local import LocalCluster as JobQueueCluster

    f, cli_out = cli_sweep
    no_dashboard = {"dashboard_address": ":0"}  # no clash with another cluster's 8787
    with JobQueueCluster(
        cores=1, processes=1, memory="2GB", local_directory=str(tmp_path / "dask"), scheduler_options=no_dashboard
    ) as cluster:
        assert "distributed.cli.dask_worker" in cluster.job_script()
        cluster.scale(jobs=2)
        with Client(cluster) as client:
            client.wait_for_workers(2, timeout=120)
            df = bbsim.sweep(f, tmp_path / "out", client=client)
            assert len(cluster.workers) == 2
            # the workers are the jobs' processes, not threads of this one
            pids = client.run(os.getpid)
            assert len(set(pids.values())) == 2 and os.getpid() not in pids.values()
    same_as_cli(tmp_path / "out", cli_out)
    assert list(df["run"]) == [0, 1, 2, 3]


def test_the_readme_slurm_cluster_writes_its_job_script():
    """The README's SLURMCluster(...) with its arguments as written there builds its sbatch
    script (nothing is submitted)."""
    import re

    from dask_jobqueue import SLURMCluster

    from conftest import REPO

    readme = (REPO / "README.md").read_text()
    call = re.search(r"cluster = SLURMCluster\((.*)\)", readme)
    assert call, "the README's Python section shows no SLURMCluster(...)"
    kwargs = eval(f"dict({call.group(1)})")  # noqa: S307 - the README's own literal arguments
    assert kwargs == {"cores": 4, "processes": 4, "memory": "8GB", "walltime": "00:30:00"}
    with SLURMCluster(**kwargs, scheduler_options={"dashboard_address": ":0"}) as cluster:
        script = cluster.job_script()
    assert script.startswith("#!/usr/bin/env bash")
    lines = ["#SBATCH -n 1", "#SBATCH --cpus-per-task=4", "#SBATCH --mem=8G", "#SBATCH -t 00:30:00", "--nworkers 4", "--nthreads 1"]
    for line in lines:
        assert line in script, (line, script)
    assert "distributed.cli.dask_worker" in script
