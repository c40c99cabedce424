"""bbsim: rotor drops onto the backup bearings of active-magnetic-bearing machines.

The engine is bbsim's Rust core; the files are bbsim-output's, the same as the ``bbsim``
command-line program writes. This package converts to and from Python objects (pandas
DataFrames, NumPy arrays, dicts) and runs sweeps on a Dask cluster.

    >>> import bbsim
    >>> m = bbsim.Model.thesis_rig().with_set({"event.end_time": "1.1 s"})
    >>> r = bbsim.run(m)
    >>> r.summary["bearings"][0]["name"]
    'bb1'

Quantities are strings with units (``"290 um"``, ``"4119 rpm"``) or floats in SI units (m,
rad/s, N/m, ...). Model keys and their values are those of the model file
(docs/model-file.md); ``Model.with_set`` takes the paths of ``bbsim run --set``.
"""

from __future__ import annotations

import json
import os
from typing import Any, Callable, Iterable, Mapping, Sequence

from . import _bbsim
from ._bbsim import Model, ModelError, SimulationError, __version__

__all__ = [
    "Model",
    "ModelError",
    "SimulationError",
    "Result",
    "run",
    "modes",
    "analyze",
    "sweep",
    "__version__",
]

Quantity = "str | float"


def _progress_callback(progress: Any, total: float, unit: str, scale: float) -> tuple[Callable | None, Any]:
    """(callback, bar): a callable is used as it is; True makes a tqdm bar (tqdm.auto: a
    widget in Jupyter, text elsewhere) that the callback moves to ``value * scale``."""
    if progress is None or progress is False:
        return None, None
    if callable(progress):
        return progress, None
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("progress=True needs tqdm: pip install tqdm") from e
        bar = tqdm(total=round(total * scale), unit=unit)

        def move(value: float, *_: Any) -> None:
            bar.update(round(value * scale) - bar.n)

        return move, bar
    raise TypeError(f"progress = {progress!r}: expected None, True or a callable")


class Result:
    """A drop that ran: its summary, its time series, and its files on request.

    ``summary`` is the dict of summary.json; ``timeseries`` a pandas DataFrame with the
    columns of timeseries.parquet (SI units, the unit in each name); ``write(out)`` writes the
    files of ``bbsim run --out`` (byte for byte the same time series and plots).

    A drop cut short by an error is a Result too, carried by the SimulationError as
    ``err.result``: ``summary`` then has the ``error`` and the ``cut-short`` warning, the time
    series ends at the stop, and ``write`` writes what ``bbsim run`` writes for that drop.
    """

    def __init__(self, native: _bbsim.RunResult):
        self._r = native
        self._summary: dict | None = None
        self._figures: list | None = None
        self._timeseries = None

    @property
    def summary(self) -> dict:
        """summary.json as a dict (the wall time is this run's)."""
        if self._summary is None:
            self._summary = json.loads(self._r.summary_json())
        return self._summary

    @property
    def figures(self) -> dict:
        """Every figure of the drop by name, as a sweep's result columns name them:
        ``{"final_speed_rpm": 3837.2, "bb1_vval": 310.4, "bb1_vval_class": "...", ...}``
        (None where the drop has none, e.g. no contact). ``figure_units`` gives their units."""
        return {f["name"]: f["value"] for f in self._figure_list()}

    @property
    def figure_units(self) -> dict:
        """The unit of each figure by name (``"1/s"``, ``"N"``; ``""`` for a ratio, ``"class"``
        for a class name)."""
        return {f["name"]: f["unit"] for f in self._figure_list()}

    def _figure_list(self) -> list:
        if self._figures is None:
            self._figures = json.loads(self._r.figures_json())
        return self._figures

    @property
    def channels(self) -> list[str]:
        """The time series' column names, in order."""
        return list(self._r.channels)

    @property
    def wall_s(self) -> float:
        """Wall time of the drop, s."""
        return self._r.wall_s

    @property
    def error(self) -> str | None:
        """Why the drop was cut short (summary.json's ``error``), or None for a complete drop."""
        return self._r.error

    @property
    def timeseries(self):
        """The time series as a pandas DataFrame: one row per sample, float64 columns named as
        in timeseries.parquet (``t_s``, ``bb1_x_m``, ``rotor_speed_rpm``, ...)."""
        if self._timeseries is None:
            import numpy as np
            import pandas as pd

            names = self.channels
            data = np.frombuffer(self._r.columns_bytes(), dtype="<f8").reshape(len(names), self._r.rows)
            self._timeseries = pd.DataFrame({n: data[i] for i, n in enumerate(names)}, copy=False)
        return self._timeseries

    def write(self, out: str | os.PathLike, *, csv: bool = False, plots: bool = True) -> None:
        """Writes the files of ``bbsim run --out OUT``: summary.json, timeseries.parquet (and
        timeseries.csv with ``csv``), and unless ``plots=False`` the orbit, speed and force plots
        and report.html."""
        self._r.write(os.fspath(out), csv, plots)

    def __repr__(self) -> str:
        s = self.summary
        return f"<bbsim.Result {s['model']}: {s['simulated_s']:.3f} s simulated, {len(s['bearings'])} bearings>"

    # -- in a notebook -------------------------------------------------------------------------

    def _bearing(self, bearing: str) -> dict:
        names = [b["name"] for b in self.summary["bearings"]]
        if bearing not in names:
            raise ValueError(f"bearing {bearing!r}: expected one of {names}")
        return self.summary["bearings"][names.index(bearing)]

    def _spin_sign(self) -> float:
        return -1.0 if self.summary.get("spin_direction") == "cw" else 1.0

    def full_spectrum(self, bearing: str) -> dict:
        """The full spectrum of the orbit at ``bearing`` (the one ``bbsim run`` draws as
        full_spectrum_<bearing>.png, docs/severity.md#full-spectrum): a dict with ``times`` (s),
        ``frequencies`` (Hz, signed: forward with the spin > 0), ``amplitude`` (segments × bins,
        m: the radius of a circular whirl at that frequency), ``running_hz`` (the rotor speed at
        each segment) and the settings (``window``, ``segment``, ``overlap``, ``resolution_hz``,
        ``sample_rate_hz``)."""
        import numpy as np

        self._bearing(bearing)
        ts = self.timeseries
        col = lambda n: np.ascontiguousarray(ts[n].to_numpy(dtype="<f8")).tobytes()
        times, freqs, amp, settings = _bbsim.full_spectrum(
            col("t_s"), col(f"{bearing}_x_m"), col(f"{bearing}_y_m"), self._spin_sign()
        )
        out = json.loads(settings)
        times = np.asarray(times)
        t = ts["t_s"].to_numpy()
        rpm = np.abs(ts["rotor_speed_rpm"].to_numpy())
        out.update(
            times=times,
            frequencies=np.asarray(freqs),
            amplitude=np.frombuffer(amp, dtype="<f8").reshape(len(times), len(freqs)),
            running_hz=np.interp(times, t, rpm) / 60.0,
        )
        return out

    def plot_orbit(self, bearing: str):
        """The orbit at ``bearing`` as a matplotlib Figure (matplotlib is an optional extra):
        the rotor centre in µm, coloured by time (grey while levitated), with the clearance
        circle, as ``bbsim run``'s orbit_<bearing>.png."""
        import matplotlib.pyplot as plt
        import numpy as np
        from matplotlib.collections import LineCollection

        b = self._bearing(bearing)
        ts = self.timeseries
        t = ts["t_s"].to_numpy()
        x, y = ts[f"{bearing}_x_m"].to_numpy() * 1e6, ts[f"{bearing}_y_m"].to_numpy() * 1e6
        fail = self.summary.get("failure_s") or t[0]
        fig, ax = plt.subplots(figsize=(6, 6))
        lev = t <= fail
        ax.plot(x[lev], y[lev], color="0.6", lw=0.8, label="levitated")
        seg = np.stack([np.column_stack([x[:-1], y[:-1]]), np.column_stack([x[1:], y[1:]])], axis=1)[~lev[1:]]
        lc = LineCollection(seg, array=t[1:][~lev[1:]], cmap="viridis", linewidths=0.8)
        ax.add_collection(lc)
        fig.colorbar(lc, ax=ax, label="time (s)", shrink=0.8)
        c = self._clearance_um(b)
        if c:
            phi = np.linspace(0, 2 * np.pi, 361)
            ax.plot(c * np.cos(phi), c * np.sin(phi), color="0.4", lw=1.0, ls="--", label="clearance")
        ax.set_aspect("equal")
        reach = max(np.abs(x).max(), np.abs(y).max(), c or 0.0) * 1.1
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        ax.set(xlabel="x (µm)", ylabel="y (µm)", title=f"Orbit at {bearing}")
        ax.legend(loc="upper right")
        return fig

    def _clearance_um(self, b: dict) -> float | None:
        c = b.get("clearance_m")
        return c * 1e6 if isinstance(c, (int, float)) else None

    def plot_full_spectrum(self, bearing: str):
        """The full-spectrum cascade at ``bearing`` as a matplotlib Figure: frequency (forward
        > 0) against time, dB re 1 µm over the 60 dB below the peak, viridis, with the 1×, ½×
        and −1× lines; the window, overlap and resolution in the title."""
        import matplotlib.pyplot as plt
        import numpy as np

        s = self.full_spectrum(bearing)
        f, t, a = s["frequencies"], s["times"], s["amplitude"]
        top = 2.5 * max(float(s["running_hz"].max()), 8.0)
        keep = np.abs(f) <= min(top, 0.5 * s["sample_rate_hz"])
        db = 20 * np.log10(np.maximum(a[:, keep], 1e-30) / 1e-6)
        hi = np.ceil(db.max())
        fig, ax = plt.subplots(figsize=(9, 6))
        m = ax.pcolormesh(f[keep], t, db, cmap="viridis", vmin=hi - 60, vmax=hi, shading="nearest")
        fig.colorbar(m, ax=ax, label="amplitude (dB re 1 µm)")
        for k, style, label in [(1.0, "w--", "1×"), (0.5, "--", "½×"), (-1.0, ":", "−1× (backward)")]:
            ax.plot(k * s["running_hz"], t, style, lw=1.2, label=label)
        ax.set(
            xlabel="frequency (Hz): backward < 0 < forward",
            ylabel="time (s)",
            title=f"Full spectrum at {bearing}: Hann {s['segment']} samples, {100 * s['overlap']:.0f} % overlap, "
            f"{s['resolution_hz']:.2f} Hz",
        )
        ax.legend(loc="upper left")
        return fig

    def plot_speeds(self):
        """The rotor's and the inner races' speeds against time as a matplotlib Figure."""
        import matplotlib.pyplot as plt

        ts = self.timeseries
        fig, ax = plt.subplots(figsize=(9, 4.5))
        ax.plot(ts["t_s"], ts["rotor_speed_rpm"].abs(), color="k", label="rotor")
        for b in self.summary["bearings"]:
            c = f"{b['name']}_race_speed_rpm"
            if c in ts:
                ax.plot(ts["t_s"], ts[c].abs(), label=f"{b['name']} inner race")
        ax.set(xlabel="time (s)", ylabel="speed (rpm)", title="Rotor and inner-race speeds")
        ax.legend()
        return fig

    def _repr_html_(self) -> str:
        """The summary table, the class badges and the orbits, as report.html shows them."""
        import html

        import numpy as np

        s = self.summary
        esc = html.escape
        rows = [
            ("simulated", f"{s['simulated_s']:.3f} s"),
            ("speed", f"{s['initial_speed_rpm']:.0f} → {s['final_speed_rpm']:.0f} rpm"),
            ("AMB failure", f"{s['failure_s']:.4f} s" if s.get("failure_s") is not None else "—"),
            ("wall time", f"{s['wall_s']:.2f} s"),
        ]
        if s.get("error"):
            rows.append(("cut short", s["error"]))
        h = [f"<div class='bbsim-result'><h3>bbsim drop: {esc(str(s['model']))}</h3><table>"]
        h += [f"<tr><th style='text-align:left'>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in rows]
        h.append("</table><table><tr><th>bearing</th><th>regime</th><th>Vval</th><th>Vval class</th><th>RDQ</th><th>RDQ class</th><th>peak force</th></tr>")
        badge = lambda text: (
            f"<span style='background:#2c7fb8;color:white;border-radius:4px;padding:1px 6px'>{esc(str(text))}</span>"
            if text
            else "—"
        )
        num = lambda v, d: f"{v:.{d}f}" if isinstance(v, (int, float)) else "—"
        for b in s["bearings"]:
            h.append(
                f"<tr><td>{esc(b['name'])}</td><td>{badge((b.get('dominant_regime') or '').replace('_', ' '))}</td>"
                f"<td>{num(b.get('vval'), 1)}</td><td>{badge(b.get('vval_class'))}</td><td>{num(b.get('rdq'), 1)}</td>"
                f"<td>{badge(b.get('rdq_class'))}</td><td>{num(b.get('peak_contact_force_n'), 0)} N</td></tr>"
            )
        h.append("</table><div style='display:flex;gap:12px;flex-wrap:wrap'>")
        ts = self.timeseries
        for b in s["bearings"]:
            name = b["name"]
            x, y = ts[f"{name}_x_m"].to_numpy() * 1e6, ts[f"{name}_y_m"].to_numpy() * 1e6
            step = max(1, len(x) // 4000)
            c = self._clearance_um(b) or float(max(np.abs(x).max(), np.abs(y).max()))
            r = 1.1 * max(c, float(np.abs(x).max()), float(np.abs(y).max()))
            pts = " ".join(f"{u:.1f},{-v:.1f}" for u, v in zip(x[::step], y[::step]))
            h.append(
                f"<figure style='margin:0'><svg viewBox='{-r:.1f} {-r:.1f} {2 * r:.1f} {2 * r:.1f}' width='260' height='260'>"
                f"<circle cx='0' cy='0' r='{c:.1f}' fill='none' stroke='#888' stroke-dasharray='4' vector-effect='non-scaling-stroke'/>"
                f"<polyline points='{pts}' fill='none' stroke='#2c7fb8' stroke-width='1' vector-effect='non-scaling-stroke'/></svg>"
                f"<figcaption>orbit at {esc(name)} (µm, clearance circle)</figcaption></figure>"
            )
        h.append("</div></div>")
        return "".join(h)


def run(model: Model, *, progress: bool | Callable[[float, float], None] | None = None, allow_large: bool = False) -> Result:
    """Runs the drop of ``model`` and keeps its samples in memory.

    The GIL is released while it runs: drops started from several threads run in parallel.
    ``progress`` is a callable ``progress(t_s, rotor_speed_rpm)``, called about every 10 ms
    of simulated time, or ``True`` for a tqdm bar (a widget in Jupyter). ``allow_large`` lifts
    the 2 GB / 600 s limits of ``bbsim run --allow-large``.

    Raises ModelError (a model the simulation refuses) or SimulationError: a drop refused before
    it starts (``.result`` None), or one that diverged, whose message says when and where and
    whose ``.result`` is the Result up to there (``summary`` with ``error``, ``timeseries`` to
    the stop, ``write(out)`` the files of ``bbsim run`` for it).

    Ctrl-C (KeyboardInterrupt) stops the drop within about 50 ms when it runs on the main
    thread; an exception raised by ``progress`` stops it too and is raised.
    """
    cb, bar = _progress_callback(progress, model.end_time_s, "ms", 1000.0)
    try:
        native = _bbsim.run(model, cb, allow_large)
    except SimulationError as e:
        partial = getattr(e, "result", None)
        e.result = Result(partial) if isinstance(partial, _bbsim.RunResult) else None
        raise
    finally:
        if bar is not None:
            bar.close()
    return Result(native)


def modes(model: Model, speeds: Iterable[Quantity] = (0.0,), *, num_modes: int = 12, full: bool = False):
    """Complex modes at each speed (``bbsim modes --json``) as a pandas DataFrame, one row per
    speed and mode: speed_rpm, speed_rad_s, mode (1-based), natural and damped frequencies
    (Hz and rad/s), damping_ratio, log_dec, whirl, rigid_body, overdamped.

    ``speeds``: strings with units ("4119 rpm") or floats in rad/s.
    """
    import pandas as pd

    doc = json.loads(_bbsim.modes_json(model, list(speeds), num_modes, full))
    rows = []
    for s in doc["speeds"]:
        for i, m in enumerate(s["modes"]):
            row = {"speed_rpm": s["speed_rpm"], "speed_rad_s": s["speed_rad_s"], "mode": i + 1}
            row.update({k: v for k, v in m.items() if k != "shape"})
            rows.append(row)
    return pd.DataFrame(rows)


def analyze(
    x: Sequence[float],
    y: Sequence[float],
    *,
    clearance: Quantity,
    fs: Quantity | None = None,
    t: Sequence[float] | None = None,
    spin: str = "ccw",
    speed: Quantity | Sequence[float] | None = None,
    force: Sequence[float] | None = None,
    stiffness: Quantity | None = None,
    damping: Quantity | None = None,
    max_force: Quantity | None = None,
    rated_speed: Quantity | None = None,
    mass: Quantity | None = None,
    rdq_scale: float | None = None,
    vertical: bool = False,
    window: int = 1000,
    window_a: int = 60_000,
    touch_fraction: float = 0.98,
    whirl_contact_share: float = 0.8,
    start: Quantity | None = None,
) -> dict:
    """The severity figures of one record (``bbsim analyze``): NumPy arrays (or sequences) in,
    a dict out with the keys of one record of ``bbsim analyze --json`` (``path`` is None).

    ``x``, ``y``: the rotor centre relative to the bearing centre, m. ``t``: times, s (or
    ``fs``: the sampling rate, Hz or a string such as "10 kHz"). ``speed``: the rotor speed for
    RDQ, a quantity or an array in rad/s; ``force``: the contact force, N (gives the
    impulse). RDQ also needs ``stiffness``, ``damping``, ``max_force``, ``rated_speed`` and
    ``mass``. ``start`` is ``--from``: analyse from this time on. The other keywords are the
    flags of ``bbsim analyze`` with ``_`` for ``-``.
    """
    import numpy as np

    def col(v: Any) -> bytes | None:
        if v is None:
            return None
        return np.ascontiguousarray(v, dtype="<f8").tobytes()

    speed_value, speed_array = (None, None)
    if speed is not None:
        if isinstance(speed, (str, float, int)):
            speed_value = speed
        else:
            speed_array = col(speed)
    doc = _bbsim.analyze_json(
        col(x),
        col(y),
        clearance,
        fs,
        col(t),
        spin,
        speed_value,
        speed_array,
        col(force),
        {"stiffness": stiffness, "damping": damping, "max_force": max_force, "rated_speed": rated_speed, "mass": mass},
        rdq_scale,
        vertical,
        window,
        window_a,
        touch_fraction,
        whirl_contact_share,
        start,
    )
    return json.loads(doc)


def sweep(
    file: str | os.PathLike,
    out: str | os.PathLike,
    *,
    client: Any = None,
    jobs: int | None = None,
    resume: bool = False,
    shard: tuple[int, int] | None = None,
    progress: bool | Callable[[int, int], None] | None = None,
):
    """Runs a sweep file (``bbsim sweep FILE --out OUT``) and returns its results table
    (results.parquet, one row per run) as a pandas DataFrame.

    Without ``client`` the runs go on ``jobs`` threads here (default: all cores). With a
    ``dask.distributed.Client`` each run is a task on the cluster's workers; this process keeps
    the journal ``runs.jsonl`` (each run appended and synced as it arrives), so a sweep stopped
    at any moment continues with ``resume=True`` without losing or repeating a run, exactly as
    ``bbsim sweep --resume``. The files are the CLI's: sweep.json, runs.jsonl, results.csv,
    results.parquet, plots/. ``shard=(i, n)`` runs every n-th run from the i-th (1-based).
    ``progress``: ``progress(done, total)`` after each run, or ``True`` for a tqdm bar.

    Ctrl-C (KeyboardInterrupt) stops a local sweep within about 50 ms: the runs in progress are
    dropped, not journalled, and ``resume=True`` runs them again, so nothing is lost or repeated.

    On a cluster the workers need this package (the same version), and the files the base
    model reads (run-out tables) and, with ``timeseries = true``, ``out`` at the same paths.
    """
    import pandas as pd

    sw = _bbsim.Sweep.open(os.fspath(file), os.fspath(out), resume, shard)
    pending = sw.pending_tasks()
    total = len(pending)
    cb, bar = _progress_callback(progress, float(total), "runs", 1.0)
    done = 0

    def tick() -> None:
        nonlocal done
        done += 1
        if cb is not None:
            cb(done, total)

    try:
        if client is None:
            sw.run_local(jobs, tick)
        else:
            _sweep_on(client, sw, pending, tick)
    finally:
        if bar is not None:
            bar.close()
    sw.finish()
    try:
        return pd.read_parquet(os.path.join(os.fspath(out), "results.parquet"))
    except ImportError:  # no Parquet engine (pyarrow): the CSV, numbers in shortest round-trip form
        return pd.read_csv(os.path.join(os.fspath(out), "results.csv"))


def _sweep_on(client: Any, sw: "_bbsim.Sweep", pending: list[str], tick: Callable[[], None]) -> None:
    """Sends each task to the Dask cluster; journals each line as its run comes back."""
    import uuid

    from dask.distributed import as_completed

    # a key per run of this call (the dashboard shows the run ids); pure=False: a run is never
    # taken from a cache
    call = uuid.uuid4().hex[:8]
    futures = [
        client.submit(_bbsim.run_task, task, key=f"bbsim-{sw.fingerprint[:8]}-{call}-run-{json.loads(task)['id']}", pure=False)
        for task in pending
    ]
    try:
        for future in as_completed(futures):
            sw.append(future.result())
            future.release()
            tick()
    finally:
        for f in futures:
            f.cancel()
