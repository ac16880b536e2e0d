"""Run the lbde solver on a scene and load what it wrote.

    run = run_scene(lbde, "poiseuille.toml", out_dir, {"domain.ny": 32, "collision.model": "trt"})
    run.summary["lattice"]["h"], run.fields.ux[j, i], run.fields.y[:, 0]

Command: `lbde run SCENE --out DIR [--set key=value]... [--threads N] --quiet`.
Exit status: 0 ok, 2 bad input, 3 diverged, 1 other; any non-zero status raises SolverError
carrying the solver's stderr.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import time
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

EXIT_MEANING = {1: "solver error", 2: "bad input", 3: "diverged"}
FIELD_COLUMNS = ("x", "y", "ux", "uy", "rho", "p", "solid")


class SolverError(RuntimeError):
    """The solver exited with a non-zero status or wrote incomplete output."""


def lbde_path(cli_value: str | None) -> Path:
    """The solver binary: the --lbde argument, else the LBDE environment variable."""
    value = cli_value or os.environ.get("LBDE")
    if not value:
        raise SolverError("no solver binary: pass --lbde PATH or set LBDE")
    path = Path(value).resolve()
    if not path.is_file() or not os.access(path, os.X_OK):
        raise SolverError(f"solver binary not found or not executable: {path}")
    return path


def tool_path(lbde, name: str, env_var: str) -> Path:
    """A verification tool built beside lbde (build target `name`): $env_var if set, else
    <build tree>/verification/<name> next to lbde's solver/ folder."""
    env = os.environ.get(env_var)
    p = Path(env) if env else Path(lbde).resolve().parent.parent / "verification" / name
    if not p.is_file():
        raise FileNotFoundError(f"{name} not found at {p} (build target {name})")
    return p


def read_scene(path) -> dict:
    """The scene file as a dict (cases read their physical parameters from it)."""
    with open(path, "rb") as f:
        return tomllib.load(f)


def toml_literal(value) -> str:
    """A Python value written as a TOML literal, for `--set key=value`."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ValueError(f"non-finite value {value!r} cannot be passed to the solver")
        return repr(value)  # shortest repr that round-trips the double exactly
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a valid TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ",".join(toml_literal(v) for v in value) + "]"
    if isinstance(value, dict):  # an inline table (an array of them: an array of tables)
        return "{" + ", ".join(f"{k} = {toml_literal(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"cannot write {type(value).__name__} as a TOML literal")


def read_csv(path, error=None) -> dict:
    """A numeric CSV written by lbde (a header line, then rows) as {column: float array}; a
    header-only file gives empty arrays. The one reader of lbde's CSV outputs (timeseries.csv,
    particles_*.csv, hydro_forces.csv, fields_*.csv), for the cases, the benchmark's user runs and
    the HET analysis. A missing file, a missing header or a row of another width raises `error`
    (default SolverError)."""
    error = error or SolverError
    path = Path(path)
    if not path.is_file():
        raise error(f"{path}: missing")
    with open(path) as f:
        header = f.readline().strip().split(",")
    if not header or header == [""]:
        raise error(f"{path}: no header line")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "input contained no data": a header-only file
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        data = np.zeros((0, len(header)))
    if data.shape[1] != len(header):
        raise error(f"{path}: {data.shape[1]} columns, header has {len(header)}")
    return {name: data[:, k] for k, name in enumerate(header)}


@dataclass
class Fields:
    """Final fields on the (ny, nx) node grid, indexed [j, i]; SI units."""

    x: np.ndarray
    y: np.ndarray
    ux: np.ndarray
    uy: np.ndarray
    rho: np.ndarray
    p: np.ndarray
    solid: np.ndarray

    @classmethod
    def from_csv(cls, path: Path, nx: int, ny: int) -> "Fields":
        data = read_csv(path)
        header = list(data)
        if tuple(header[: len(FIELD_COLUMNS)]) != FIELD_COLUMNS:
            raise SolverError(f"{path}: unexpected header {header}")
        rows = len(data["x"])
        if rows != nx * ny:
            raise SolverError(f"{path}: {rows} rows, expected nx*ny = {nx * ny}")
        cols = {name: data[name].reshape(ny, nx) for name in FIELD_COLUMNS}
        cols["solid"] = cols["solid"].astype(bool)
        return cls(**cols)


@dataclass
class SolverRun:
    out: Path
    command: list[str]
    summary: dict
    fields: Fields | None

    @property
    def lattice(self) -> dict:
        return self.summary["lattice"]


def build_command(lbde: Path, scene: Path, out: Path, settings: dict | None,
                  threads: int | None) -> list[str]:
    cmd = [str(lbde), "run", str(scene), "--out", str(out), "--quiet"]
    for key, value in (settings or {}).items():
        cmd += ["--set", f"{key}={toml_literal(value)}"]
    if threads:
        cmd += ["--threads", str(threads)]
    return cmd


def run_scene(lbde: Path, scene: Path, out: Path, settings: dict | None = None,
              threads: int | None = None, load_fields: bool = True,
              timeout_s: float | None = 3600.0, unsets=()) -> SolverRun:
    """Run one scene with overrides (`--unset KEY` for each of unsets first); return its summary
    and final fields."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    if threads is None and os.environ.get("LBDE_THREADS"):
        threads = int(os.environ["LBDE_THREADS"])
    cmd = build_command(Path(lbde), Path(scene), out, settings, threads)
    for u in unsets:
        cmd += ["--unset", u]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    if proc.returncode != 0:
        meaning = EXIT_MEANING.get(proc.returncode, "unexpected status")
        raise SolverError(f"lbde exited with {proc.returncode} ({meaning})\n"
                          f"command: {' '.join(cmd)}\nstderr:\n{proc.stderr.strip()}")
    summary_path = out / "summary.json"
    if not summary_path.is_file():
        raise SolverError(f"lbde wrote no {summary_path}\nstderr:\n{proc.stderr.strip()}")
    summary = json.loads(summary_path.read_text())
    if summary.get("status") != "ok":
        raise SolverError(f"lbde summary status {summary.get('status')!r}\n"
                          f"command: {' '.join(cmd)}\nstderr:\n{proc.stderr.strip()}")
    fields = None
    if load_fields:
        lat = summary["lattice"]
        fields = Fields.from_csv(out / "fields_final.csv", int(lat["nx"]), int(lat["ny"]))
    return SolverRun(out=out, command=cmd, summary=summary, fields=fields)


@dataclass
class RawRun:
    """A run whose exit status is itself the subject (refusals, divergence, timing): status,
    stderr, command, summary.json (or None), output folder and wall time of the process."""
    returncode: int
    stderr: str
    command: list
    summary: dict | None
    out: Path
    wall: float = 0.0

    @property
    def rc(self) -> int:
        return self.returncode

    @property
    def line(self) -> str:
        """The first non-empty stderr line (a refusal's message)."""
        lines = [ln for ln in self.stderr.splitlines() if ln.strip()]
        return lines[0] if lines else ""

    @property
    def nlines(self) -> int:
        return len([ln for ln in self.stderr.splitlines() if ln.strip()])


def run_raw(lbde, scene, out, settings=None, threads: int | None = 1, timeout_s: float = 600.0,
            unsets=()) -> RawRun:
    """Run without raising on a non-zero exit (`--unset KEY` for each of unsets); a summary.json
    left in out by an earlier run is removed first."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    old = out / "summary.json"
    if old.exists():
        old.unlink()
    cmd = build_command(Path(lbde), Path(scene), out, settings, threads)
    for u in unsets:
        cmd += ["--unset", u]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    wall = time.perf_counter() - t0
    summary = json.loads(old.read_text()) if old.is_file() else None
    return RawRun(proc.returncode, proc.stderr, cmd, summary, out, wall)
