"""The sweep output directory: lock, spec identity, per-case files, table cache and ``results.parquet``.

Layout (``docs/INTERFACES.md`` section 5)::

    DIR/sweep.json             spec, spec sha256, package version (written once; a different spec is refused)
    DIR/sweep.lock             flock(2) lock held while a sweep runs in DIR
    DIR/tables/<key>.npz       stiffness tables, key = sha256(canonical stiffness config + version)
    DIR/cases/<case_id>.json   one finished case (written atomically; its presence = done)
    DIR/cases/<case_id>.spectrum.npz   its amplitude spectra (written before the JSON)
    DIR/results.parquet        one row per finished case (rebuilt from cases/ at the end, atomically)
    DIR/figures/*.png, DIR/logs/<case_id>.{mcap,rrd}

Every file is written to a temporary file in its directory and moved into place (``os.replace``), so
a killed sweep leaves only complete files; rerunning it skips the cases whose JSON exists.
"""

from __future__ import annotations

import datetime
import fcntl
import io
import json
import os
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from dynamics.indicators import INDICATORS as REGISTRY
from itvms import __version__
from itvms.app.sweep_case import INDICATORS, indicator_columns
from itvms.app.sweep_spec import Case, SweepSpec, SweepSpecError, canonical_json
from itvms.atomic import atomic_write_bytes, atomic_write_text
from itvms.config import KEYS
from itvms.errors import ItvmsError, TableError
from itvms.keys import UNITS
from itvms.table import StiffnessTable

__all__ = ["SweepDir", "SweepBusyError", "column_metadata", "background_text"]


def background_text(settings) -> str:
    """What the measured columns' background is (the ``[sweep] noise`` setting in words)."""
    if not settings.background:
        return "none ([sweep] noise = false)"
    if settings.noise is None:
        return "the [sensor] background of each case"
    return settings.noise.describe()


class SweepBusyError(ItvmsError):
    """Another sweep holds the lock of the output directory."""


def _unit_of_key(key: str) -> str:
    """The unit label of a config key, from its declaration (:data:`itvms.config.KEYS`)."""
    return UNITS[KEYS[key].unit].label or "1"


def column_metadata(
    grid_keys: list[str], harmonics: int, sidebands: int, noise: str
) -> dict[str, dict[str, str]]:
    """``column -> {"unit", "signal", "description"}`` for every column of ``results.parquet``.

    ``noise``: the background the measured columns were recorded with (text)."""
    vib = "vibration signal (ay1: pinion bearing acceleration, 6dof/8dof; dte_acceleration, 1dof)"
    measured = f"{vib}, measured (anti-alias filter, decimation, background: {noise}, ADC)"
    ideal = f"{vib}, ideal (noiseless, point-sampled)"
    tsa = "order-tracked time-synchronous average over revolutions of the cracked gear of the"
    md: dict[str, dict[str, str]] = {
        "case_id": {"unit": "", "signal": "", "description": "case index and key (cases/<case_id>.json)"},
    }
    for k in grid_keys:
        md[k] = {"unit": _unit_of_key(k), "signal": "", "description": f"grid value of config key {k}"}
    md.update(
        status={"unit": "", "signal": "", "description": "ok | error"},
        error={"unit": "", "signal": "", "description": "ErrorType: message of a failed case"},
        signal={"unit": "", "signal": "", "description": "name of the vibration signal"},
        revolutions={"unit": "1", "signal": "", "description": "complete revolutions in the TSA"},
        mesh_frequency_hz={"unit": "Hz", "signal": "", "description": "mesh frequency z1 n1/60"},
        shaft_frequency_hz={
            "unit": "Hz",
            "signal": "",
            "description": "rotation frequency of the cracked gear",
        },
    )
    for c in indicator_columns(harmonics, sidebands):
        if c in INDICATORS:
            e = REGISTRY[c]
            unit = "m/s²" if e.unit == "signal" else e.unit
            on = "" if e.domain == "record" else f"{tsa} "
            text = f"{e.definition} ({e.reference})"
        else:
            unit, on = "m/s²", f"amplitude spectrum of the {tsa} "
            n = c.split("_")[1][1:]
            if c.startswith("mesh"):
                text = f"mesh order {n} z_a"
            else:
                j, side = c.split("_")[2][1:], "-" if c.split("_")[2][0] == "m" else "+"
                text = f"sideband order {n} z_a {side} {j} (shaft orders of the cracked gear)"
        md[c] = {"unit": unit, "signal": f"{on}{measured}", "description": text}
        undefined = c in INDICATORS and REGISTRY[c].needs_background
        md[f"{c}_ideal"] = {
            "unit": unit,
            "signal": f"{on}{ideal}",
            "description": f"{text}; null: undefined without a background" if undefined else text,
        }
    md.update(
        dte_pp={
            "unit": "m",
            "signal": "dte (dynamic transmission error), simulated",
            "description": "peak-to-peak",
        },
        dte_mean={
            "unit": "m",
            "signal": "dte (dynamic transmission error), simulated",
            "description": "mean",
        },
        natural_frequencies_hz={
            "unit": "Hz",
            "signal": "",
            "description": "undamped natural frequencies of the linearised model at the mean mesh stiffness",
        },
        nfev={"unit": "1", "signal": "", "description": "right-hand-side evaluations of the integration"},
        table_sha256={"unit": "", "signal": "", "description": "content hash of the stiffness table"},
        table_file={"unit": "", "signal": "", "description": "cached table, relative to DIR"},
        warnings={"unit": "", "signal": "", "description": "warnings raised while computing the case"},
        wall_s={"unit": "s", "signal": "", "description": "wall time of the case (simulation + diagnostics)"},
    )
    # unit of amplitude / RMS columns is that of the signal: m/s² for ay1 and dte_acceleration alike
    return md


class SweepDir:
    """Paths and persistent state of one sweep output directory."""

    def __init__(self, out_dir: str | os.PathLike) -> None:
        self.root = Path(out_dir)
        self.cases_dir = self.root / "cases"
        self.tables_dir = self.root / "tables"
        self.figures_dir = self.root / "figures"
        self.logs_dir = self.root / "logs"
        self.results_path = self.root / "results.parquet"
        self.state_path = self.root / "sweep.json"
        #: wall times of this process's run (benchmarks): table builds by key, case writing in total
        self.table_seconds: dict[str, float] = {}
        self.table_users: dict[str, int] = {}
        self.write_seconds = 0.0

    def create(self) -> None:
        for d in (self.root, self.cases_dir, self.tables_dir, self.figures_dir):
            d.mkdir(parents=True, exist_ok=True)

    @contextmanager
    def lock(self):
        """Hold an exclusive ``flock`` on ``DIR/sweep.lock`` (released by the kernel if the process dies)."""
        path = self.root / "sweep.lock"
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = os.pread(fd, 64, 0).decode(errors="replace").strip() or "unknown"
                raise SweepBusyError(
                    f"another sweep is running in {self.root} (lock {path} held by pid {holder}); "
                    "wait for it to finish or use another --out directory"
                ) from None
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
            # temporary files of an atomic write interrupted by a kill (the lock says no writer is left)
            for d in (self.root / "cases", self.root / "tables"):
                for tmp in d.glob(".*.tmp") if d.is_dir() else ():
                    tmp.unlink(missing_ok=True)
            yield
        finally:
            os.close(fd)

    def check_spec(self, spec: SweepSpec) -> bool:
        """Record the spec in ``sweep.json`` or check it is the one recorded. Returns True if new."""
        sha = spec.sha256
        if self.state_path.exists():
            try:
                state = json.loads(self.state_path.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                raise SweepSpecError(
                    f"{self.state_path} is unreadable ({exc}); use a new --out directory"
                ) from None
            if state.get("spec_sha256") != sha:
                raise SweepSpecError(
                    f"{self.root} holds another sweep (spec sha256 {state.get('spec_sha256', '?')[:16]}..., "
                    f"itvms {state.get('version', '?')}, from {state.get('source', '?')}); this spec is "
                    f"{sha[:16]}... (itvms {__version__}, from {spec.source}). Rerun the same spec to resume, "
                    "or use a new --out directory"
                )
            return False
        state = {"spec_sha256": sha, "version": __version__, "source": spec.source, **spec.to_json()}
        atomic_write_text(self.state_path, json.dumps(state, indent=1, sort_keys=True) + "\n")
        return True

    # ------------------------------------------------------------------ cases
    def case_path(self, case_id: str) -> Path:
        return self.cases_dir / f"{case_id}.json"

    def finished(self) -> set[str]:
        """Ids of the cases with a complete JSON file."""
        return {p.name[: -len(".json")] for p in self.cases_dir.glob("*.json")}

    def write_case(
        self,
        case: Case,
        row: dict[str, Any],
        spectrum: dict | None,
        measurement: dict | None = None,
        timing: dict | None = None,
    ) -> None:
        """Persist a finished case: spectrum first, then the JSON (whose presence marks it done);
        ``measurement``: the chain the case was measured with (``"measurement"`` of the JSON);
        ``timing``: wall times of its table, dynamics and diagnostics (``"timing"``, for benchmarks)."""
        if spectrum is not None:
            buf = io.BytesIO()
            np.savez(buf, **spectrum)
            atomic_write_bytes(self.cases_dir / f"{case.case_id}.spectrum.npz", buf.getvalue())
        doc = {
            "case_id": case.case_id,
            "index": case.index,
            "key": case.key,
            "values": case.values,
            "row": row,
            "measurement": measurement,
            "timing": timing,
            "finished_at": datetime.datetime.now(datetime.UTC).isoformat(),
            "pid": os.getpid(),
        }
        atomic_write_text(
            self.case_path(case.case_id), json.dumps(doc, allow_nan=False, sort_keys=True) + "\n"
        )

    def read_case(self, case_id: str) -> dict[str, Any]:
        return json.loads(self.case_path(case_id).read_text(encoding="utf-8"))

    def read_spectrum(self, case_id: str) -> dict[str, np.ndarray] | None:
        p = self.cases_dir / f"{case_id}.spectrum.npz"
        if not p.exists():
            return None
        with np.load(p, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}

    # ------------------------------------------------------------------ tables
    def table_path(self, key: str) -> Path:
        return self.tables_dir / f"{key}.npz"

    def load_table(self, key: str):
        """The cached table of ``key``, or None (missing or failing its content-hash check)."""

        p = self.table_path(key)
        if not p.exists():
            return None
        try:
            return StiffnessTable.load(p)
        except TableError:
            return None

    # ------------------------------------------------------------------ results
    def write_results(self, spec: SweepSpec) -> Path:
        """Rebuild ``results.parquet`` from the case files (atomically); rows in case order."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        st = spec.settings
        done = self.finished()
        docs = [self.read_case(c.case_id) for c in spec.cases if c.case_id in done]
        keys = list(spec.grid)
        noise = background_text(st)
        meta = column_metadata(keys, st.harmonics, st.sidebands, noise)
        cols = list(meta)
        data: dict[str, list] = {c: [] for c in cols}
        for doc in docs:
            row = doc["row"]
            for c in cols:
                if c == "case_id":
                    data[c].append(doc["case_id"])
                elif c in keys:
                    data[c].append(doc["values"].get(c))
                else:
                    data[c].append(row.get(c))
        fields, arrays = [], []
        for c in cols:
            arr = _column(c, data[c])
            md = {k.encode(): v.encode() for k, v in meta[c].items()}
            fields.append(pa.field(c, arr.type, metadata=md))
            arrays.append(arr)
        file_md = {
            b"itvms.version": __version__.encode(),
            b"itvms.sweep.spec_sha256": spec.sha256.encode(),
            b"itvms.sweep.spec": canonical_json(spec.to_json()).encode(),
        }
        table = pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=file_md))
        buf = pa.BufferOutputStream()
        pq.write_table(table, buf)
        atomic_write_bytes(self.results_path, buf.getvalue().to_pybytes())
        return self.results_path


_STRING_COLUMNS = {"case_id", "status", "error", "signal", "table_sha256", "table_file", "warnings"}


def _column(name: str, values: list):
    import pyarrow as pa

    if name in _STRING_COLUMNS:
        return pa.array(values, type=pa.string())
    if name == "natural_frequencies_hz":
        return pa.array(values, type=pa.list_(pa.float64()))
    if name in ("revolutions", "nfev"):
        return pa.array(values, type=pa.int64())
    arr = pa.array(values)
    if pa.types.is_null(arr.type):
        return arr.cast(pa.float64())
    return arr
