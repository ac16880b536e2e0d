"""Load one HET run directory (written by `lbde run` and validation/het/run_het.py).

Files read:
    summary.json           status, time, steps, wall_time_s, steps_per_s, mlups, dem_steps, dem {...},
                           scene {...} (resolved scene)
    het_meta.json          META_REQUIRED keys (see below), written by the driver
    timeseries.csv         step, time, ..., removed_mass (cumulative eroded mass, kg), removed_count,
                           bonds, bonds_broken, particles_active
    removed.csv            step, time, id, mass, x, y, removed_mass_total (optional)
    particles_series.csv   step, time, id, x, y, vx, vy, omega, motion (3 = removed)
    particles_final.csv    id, x, y, radius, ..., bonds, motion (radii per id)
    fields_<step>.csv      x, y, ux, uy, rho, p, solid (SI), and fields_final.csv (optional, figures)

A run that `lbde run` ended because no free disk was left (run.stop_when_empty; summary.json
"emptied": true) before the time T of het_meta.json has a timeseries continued to T at its own
output interval (continue_emptied): the particle columns keep their last values (nothing is left to
erode or to break), the flow columns are NaN (not simulated). The analysis then reads such a run as
one that ran to T.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from harness import runner  # verification/harness: on sys.path in every HET entry point

META_REQUIRED = ("cohesion_over_d", "dP", "L", "x_in", "x_out", "H", "d_h", "M0", "rho_s", "thickness")
REMOVED_MOTION = 3  # dem::Motion::inactive: removed (eroded)
FIELDS_RE = re.compile(r"^fields_(\d+)\.csv$")


class RunDataError(RuntimeError):
    """A run directory lacks a file, a column or a meta key the analysis needs."""


def read_csv(path: Path) -> dict:
    """A numeric CSV with a header line as {column: array} (empty arrays if there are no rows),
    through the harness's reader of lbde's CSV outputs; a defect raises RunDataError."""
    return runner.read_csv(path, error=RunDataError)


def _need(cols: dict, names, path) -> None:
    missing = [c for c in names if c not in cols]
    if missing:
        raise RunDataError(f"{path}: missing column(s) {missing}; has {sorted(cols)}")


@dataclass
class Snapshot:
    """Disks of one particles_series.csv output step still in the sample (motion != removed)."""

    step: int
    time: float
    id: np.ndarray
    x: np.ndarray
    y: np.ndarray
    radius: np.ndarray


@dataclass
class Run:
    path: Path
    meta: dict
    summary: dict
    timeseries: dict
    removed: dict | None
    radius_by_id: np.ndarray
    snapshots: list = field(default_factory=list)
    fields_files: list = field(default_factory=list)   # [(step, Path)] sorted by step

    @property
    def name(self) -> str:
        return self.path.name

    @property
    def cohesion(self) -> float:
        return float(self.meta["cohesion_over_d"])

    def mean_diameter(self) -> float:
        """Mean disk diameter: meta d_mean if given, else 2 x the mean radius of particles_final.csv."""
        if "d_mean" in self.meta:
            return float(self.meta["d_mean"])
        return 2.0 * float(np.mean(self.radius_by_id[np.isfinite(self.radius_by_id)]))


def _snapshots(ps: dict, radius_by_id: np.ndarray) -> list:
    steps = ps["step"].astype(np.int64)
    order = np.argsort(steps, kind="stable")
    steps = steps[order]
    cols = {k: v[order] for k, v in ps.items()}
    out = []
    bounds = np.flatnonzero(np.diff(steps)) + 1
    for a, b in zip(np.r_[0, bounds], np.r_[bounds, steps.size]):
        if b <= a:
            continue
        ids = cols["id"][a:b].astype(np.int64)
        keep = cols["motion"][a:b].astype(int) != REMOVED_MOTION
        if np.any(ids >= radius_by_id.size):
            raise RunDataError("particles_series.csv has ids beyond particles_final.csv")
        out.append(Snapshot(int(steps[a]), float(cols["time"][a]), ids[keep], cols["x"][a:b][keep],
                            cols["y"][a:b][keep], radius_by_id[ids[keep]]))
    return out


# timeseries columns that cannot change once no free disk is left (the others are flow quantities)
PARTICLE_COLUMNS = ("removed_mass", "removed_count", "bonds", "bonds_broken", "particles_active")


def continue_emptied(ts: dict, summary: dict, T: float) -> dict:
    """The timeseries of a run that stopped emptied (see the module docstring), continued to T."""
    steps = np.asarray(ts["step"], dtype=float)
    dt = float(summary.get("dt") or 0.0)
    if not summary.get("emptied") or steps.size < 2 or not dt > 0:
        return ts
    # Continued from the last row at the last step dt (summary.json dt: an adaptive step's final one),
    # in time from the last row's time: with an adaptive step, time is not step x dt.
    every = steps[-1] - steps[-2]
    t_last = float(np.asarray(ts["time"], dtype=float)[-1])
    target = steps[-1] + round((T - t_last) / dt)
    if not every > 0 or steps[-1] >= target:
        return ts
    extra = np.arange(steps[-1] + every, target + 0.5, every)
    if extra.size == 0 or extra[-1] < target:
        extra = np.r_[extra, float(target)]
    out = {}
    for k, v in ts.items():
        v = np.asarray(v, dtype=float)
        fill = (extra if k == "step" else t_last + (extra - steps[-1]) * dt if k == "time"
                else np.full(extra.size, v[-1] if k in PARTICLE_COLUMNS else np.nan))
        out[k] = np.r_[v, fill]
    return out


def load_run(path, need_snapshots: bool = True, allow_diverged: bool = False) -> Run:
    """Read every file of a run directory the HET analysis uses; RunDataError names what is missing.
    allow_diverged: a run the solver stopped as diverged (summary status "diverged") has no final
    particle file; it is read without one (empty radius_by_id, no snapshots)."""
    path = Path(path)
    if not path.is_dir():
        raise RunDataError(f"{path}: not a directory")
    try:
        summary = json.loads((path / "summary.json").read_text())
        meta = json.loads((path / "het_meta.json").read_text())
    except FileNotFoundError as exc:
        raise RunDataError(f"{path}: missing {Path(exc.filename).name}") from None
    missing = [k for k in META_REQUIRED if k not in meta]
    if missing:
        raise RunDataError(f"{path / 'het_meta.json'}: missing key(s) {missing}")
    ts = read_csv(path / "timeseries.csv")
    _need(ts, ("step", "time", "removed_mass"), path / "timeseries.csv")
    if "T" in meta:
        ts = continue_emptied(ts, summary, float(meta["T"]))
    removed = read_csv(path / "removed.csv") if (path / "removed.csv").is_file() else None
    if allow_diverged and summary.get("status") == "diverged" and not (path / "particles_final.csv").is_file():
        return Run(path, meta, summary, ts, removed, np.zeros(0), [], [])
    final = read_csv(path / "particles_final.csv")
    _need(final, ("id", "radius"), path / "particles_final.csv")
    ids = final["id"].astype(np.int64)
    radius_by_id = np.full(int(ids.max()) + 1 if ids.size else 0, np.nan)
    radius_by_id[ids] = final["radius"]
    snaps = []
    if need_snapshots:
        ps = read_csv(path / "particles_series.csv")
        _need(ps, ("step", "time", "id", "x", "y", "motion"), path / "particles_series.csv")
        snaps = _snapshots(ps, radius_by_id)
    fields = sorted((int(m.group(1)), p) for p in path.glob("fields_*.csv")
                    if (m := FIELDS_RE.match(p.name)))
    return Run(path, meta, summary, ts, removed, radius_by_id, snaps, fields)


@dataclass
class FieldGrid:
    """A fields_<step>.csv on its node grid, arrays indexed [j, i]."""

    x: np.ndarray   # node x (1D, nx)
    y: np.ndarray   # node y (1D, ny)
    ux: np.ndarray
    uy: np.ndarray
    p: np.ndarray
    solid: np.ndarray

    @property
    def speed(self) -> np.ndarray:
        return np.hypot(self.ux, self.uy)


def read_fields(path) -> FieldGrid:
    """fields_*.csv (x, y, ux, uy, rho, p, solid; rows j-major) as grids."""
    c = read_csv(path)
    _need(c, ("x", "y", "ux", "uy", "p", "solid"), path)
    xs, ys = np.unique(c["x"]), np.unique(c["y"])
    nx, ny = xs.size, ys.size
    if nx * ny != c["x"].size:
        raise RunDataError(f"{path}: {c['x'].size} rows do not form a {nx} x {ny} grid")
    i = np.searchsorted(xs, c["x"])
    j = np.searchsorted(ys, c["y"])
    grid = {}
    for k in ("ux", "uy", "p", "solid"):
        a = np.zeros((ny, nx))
        a[j, i] = c[k]
        grid[k] = a
    return FieldGrid(xs, ys, grid["ux"], grid["uy"], grid["p"], grid["solid"].astype(bool))
