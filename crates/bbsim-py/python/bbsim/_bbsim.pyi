"""Type stubs of bbsim's native module (PyO3). The public API is in ``bbsim``; this module is
its conversion layer: JSON text and raw little-endian float64 bytes where ``bbsim`` makes
dicts, DataFrames and arrays."""

from os import PathLike
from typing import Any, Callable, Mapping, Sequence

__version__: str

class ModelError(ValueError):
    """A model (or an argument) that bbsim refuses."""

    key: str
    """The key path of the first problem (``backup_bearings[0].friction``; "" for the whole file)."""
    value: str | None
    """The value as written, if there is one."""
    message: str
    """What was expected (or what is wrong)."""
    errors: list[dict[str, Any]]
    """Every problem found: dicts with ``key``, ``value``, ``message``, ``line``."""

class SimulationError(RuntimeError):
    """A drop that could not be completed (the message says when and where)."""

    result: Any
    """The drop up to the error (``bbsim.run`` makes it a ``bbsim.Result``), or None when the
    drop was refused before it started."""

Quantity = str | float

class Model:
    """A validated bbsim model, with the text it came from and the overrides applied to it."""

    @staticmethod
    def load(path: str | PathLike[str], set: Mapping[str, Any] | None = None) -> Model:
        """Loads a model file (TOML); ``set``: overrides as for ``with_set``. Raises ModelError."""
    @staticmethod
    def thesis_rig() -> Model:
        """The built-in thesis rig (examples/thesis_rig.toml)."""
    @staticmethod
    def from_toml(text: str, name: str = "model", dir: str | PathLike[str] | None = None) -> Model:
        """A model from TOML text; ``dir``: the folder its file names are relative to."""
    def with_set(self, sets: Mapping[str, Any]) -> Model:
        """A copy with more overrides, ``{key path: value}`` as ``bbsim run --set KEY=VALUE``:
        a string is the VALUE as written after ``=``; numbers, booleans and lists are TOML."""
    def check(self, allow_large: bool = False) -> str:
        """The ``bbsim check`` summary as text (warnings last). Raises ModelError for a drop
        that ``bbsim run`` would refuse."""
    @property
    def name(self) -> str: ...
    @property
    def sets(self) -> list[str]:
        """The overrides applied, ``KEY=VALUE``, in order."""
    @property
    def toml(self) -> str:
        """The model text with the overrides applied."""
    @property
    def source(self) -> str:
        """Where the model came from (a path, or the built-in rig)."""
    @property
    def end_time_s(self) -> float:
        """``event.end_time``, s."""

class RunResult:
    """A drop that ran, its samples in memory."""

    def summary_json(self) -> str: ...
    def figures_json(self) -> str:
        """Every figure by name: a JSON list of ``{name, value, unit, label}``."""
    @property
    def channels(self) -> list[str]: ...
    @property
    def rows(self) -> int: ...
    @property
    def wall_s(self) -> float: ...
    @property
    def error(self) -> str | None:
        """Why the drop was cut short (summary.json's ``error``), or None."""
    def columns_bytes(self) -> bytes:
        """The samples column by column, little-endian float64 (channels × rows)."""
    def write(self, out: str, csv: bool, plots: bool) -> None:
        """The files of ``bbsim run --out`` (of a drop cut short too, without raising)."""

def run(model: Model, progress: Callable[[float, float], Any] | None = None, allow_large: bool = False) -> RunResult:
    """Runs the drop with the GIL released; a Ctrl-C on the main thread (or an exception of
    ``progress``) stops it within ~50 ms and is raised. A drop cut short raises SimulationError
    with the partial RunResult in ``.result``."""

def modes_json(model: Model, speeds: Sequence[Quantity], num_modes: int, full: bool) -> str:
    """``bbsim modes --json`` at the speeds (strings with units, or rad/s)."""

def full_spectrum(t: bytes, x: bytes, y: bytes, spin_sign: float) -> tuple[list[float], list[float], bytes, str]:
    """The full spectrum of an orbit (columns as little-endian float64): segment times,
    signed frequencies, the amplitude (segments × bins, float64 bytes) and the settings as JSON."""

def analyze_json(
    x: bytes,
    y: bytes,
    clearance: Quantity,
    fs: Quantity | None,
    t: bytes | None,
    spin: str,
    speed: Quantity | None,
    speed_array: bytes | None,
    force: bytes | None,
    rdq: Mapping[str, Quantity | None],
    rdq_scale: float | None,
    vertical: bool,
    window: int,
    window_a: int,
    touch_fraction: float,
    whirl_contact_share: float,
    start: Quantity | None,
) -> str:
    """One record of ``bbsim analyze --json`` (``path`` null); the columns as float64 bytes."""

class Sweep:
    """A sweep opened in its folder."""

    @staticmethod
    def open(file: str, out: str, resume: bool = False, shard: tuple[int, int] | None = None) -> Sweep: ...
    @property
    def name(self) -> str: ...
    @property
    def fingerprint(self) -> str: ...
    def pending_tasks(self) -> list[str]:
        """The runs still to run, each a task (JSON text) for ``run_task``."""
    def run_local(self, jobs: int | None = None, tick: Callable[[], Any] | None = None) -> None:
        """Runs the pending runs here, the GIL released; ``tick()`` after each, on this thread.
        A Ctrl-C (or an exception of ``tick``) stops the runs in progress, journals none of them
        and is raised: ``resume`` continues with them."""
    def append(self, line: str) -> None:
        """Appends a journal line (from ``run_task``), synced to disk."""
    def finish(self) -> tuple[int, int, list[str] | str]:
        """results.csv, results.parquet, plots: (rows, failed, plot files or why none)."""

def run_task(task: str) -> str:
    """Runs one sweep task (GIL released): its journal line."""
