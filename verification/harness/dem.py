"""DEM helpers of the harness, shared by the DEM verification cases (dem_impact, dem_damped_impact,
dem_oblique_impact, dem_bond, dem_gas, dem_stability).

They only run `lbde run SCENE --out DIR --set ...` and read what it wrote:
    summary.json          dem info (dt, dt_crit, mass convention), dem_final, throughput
    timeseries.csv        dem_kinetic, dem_elastic, ..., contacts, bonds, bonds_broken
    particles_series.csv  step,time,id,x,y,vx,vy,omega,motion (every particle_series_every steps)
    particles_final.csv   id,x,y,radius,vx,vy,omega,theta,fx,fy,torque,...,bonds,motion

Nothing here knows the physics of a case; each case.py states its own reference and thresholds.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import runner



def run(lbde, scene, out, settings=None, threads: int | None = 1,
        force_if_refused: bool = False) -> runner.SolverRun:
    """One DEM-only run (no fields to load); raises runner.SolverError on a non-zero exit.
    Small systems run on one thread: the machine is shared, and thread start-up would dominate.
    force_if_refused: if lbde refuses dem.dt (exit 2 naming dem.dt: above dem.safety x the
    critical-step bound), run again with dem.force_dt = true. The returned run carries
    `forced` (bool) and `refusal` (lbde's message, or "")."""
    try:
        r = runner.run_scene(lbde, scene, out, settings, threads=threads, load_fields=False)
        r.forced, r.refusal = False, ""
        return r
    except runner.SolverError as exc:
        msg = str(exc)
        if not (force_if_refused and "exited with 2" in msg and "'dem.dt'" in msg):
            raise
    r = runner.run_scene(lbde, scene, out, {**(settings or {}), "dem.force_dt": True}, threads=threads,
                         load_fields=False)
    r.forced, r.refusal = True, msg.splitlines()[-1]
    return r


def timeseries(run) -> dict:
    return runner.read_csv(Path(run.out) / "timeseries.csv")


def particles_final(run) -> dict:
    return runner.read_csv(Path(run.out) / "particles_final.csv")


def particle_series(run) -> dict:
    """particles_series.csv as {column: array of shape (rows, particles)}; 'step' and 'time' as
    1-D arrays. Rows of one output step list every disk in increasing id."""
    c = runner.read_csv(Path(run.out) / "particles_series.csv")
    n = int(c["id"].max()) + 1
    rows = len(c["id"]) // n
    if rows * n != len(c["id"]) or np.any(c["id"].reshape(rows, n) != np.arange(n)):
        raise runner.SolverError(f"{run.out}/particles_series.csv: rows are not one per disk and step")
    out = {k: v.reshape(rows, n) for k, v in c.items() if k not in ("step", "time", "id")}
    out["step"] = c["step"].reshape(rows, n)[:, 0]
    out["time"] = c["time"].reshape(rows, n)[:, 0]
    return out


def crossing(t, f, start: int = 0, upward: bool = True):
    """(time, index) of the first sign change of f after index `start`: for upward, the first k
    with f[k] > 0 after f[k-1] <= 0 (downward: f[k] <= 0 after f[k-1] > 0); the time is located
    inside the step by linear interpolation of f between samples k-1 and k. (None, None) if none."""
    for k in range(max(start, 1), len(f)):
        hit = (f[k] > 0.0 >= f[k - 1]) if upward else (f[k] <= 0.0 < f[k - 1])
        if hit:
            # linear interpolation of f between (t[k-1], f[k-1]) and (t[k], f[k]): f = 0 at
            return float(t[k - 1] + (t[k] - t[k - 1]) * (-f[k - 1]) / (f[k] - f[k - 1])), k
    return None, None


def parabolic_peak(t, f) -> tuple[float, float]:
    """(time, value) of the maximum of f, refined by the parabola through the largest sample and its
    two neighbours (three-point quadratic interpolation)."""
    k = int(np.argmax(f))
    if k == 0 or k == len(f) - 1:
        return float(t[k]), float(f[k])
    y0, y1, y2 = f[k - 1], f[k], f[k + 1]
    den = y0 - 2.0 * y1 + y2
    if den >= 0.0:
        return float(t[k]), float(y1)
    s = 0.5 * (y0 - y2) / den                      # vertex offset in steps, |s| <= 1/2
    return float(t[k] + s * (t[k + 1] - t[k])), float(y1 - 0.25 * (y0 - y2) * s)  # vertex of the parabola


def mass_properties(convention: str, radius, density, thickness: float = 1.0):
    """(m, I) of a disk for dem.mass_convention, as solver/dem/mass_convention.hpp."""
    r = np.asarray(radius, dtype=float)
    if convention == "disk":
        m = density * math.pi * r**2 * thickness   # solid cylinder: m = rho pi r^2 t
        return m, 0.5 * m * r**2                   # cylinder about its axis: I = m r^2 / 2
    if convention == "sphere":
        m = 4.0 / 3.0 * math.pi * r**3 * density   # sphere: m = 4/3 pi r^3 rho
        return m, 0.4 * m * r**2                   # sphere: I = 2/5 m r^2
    raise ValueError(f"unknown mass convention {convention!r}")


def damping_ratio(e: float) -> float:
    """Damping ratio of the linear spring-dashpot with restitution e:
    zeta = -ln e / sqrt(pi^2 + ln^2 e) (Tsuji et al. 1992; Schaefer, Dippel & Wolf 1996)."""
    if e >= 1.0:
        return 0.0
    if e <= 0.0:
        return 1.0
    le = math.log(e)
    return -le / math.sqrt(math.pi**2 + le * le)  # zeta from e, linear spring-dashpot


def throughput(runs) -> dict:
    """DEM throughput over runs: disk-steps per second from summary.json dem_disk_steps_per_s."""
    v = np.array([float(r.summary.get("dem_disk_steps_per_s", float("nan"))) for r in runs])
    v = v[np.isfinite(v) & (v > 0)]
    if v.size == 0:
        return {"median": float("nan"), "min": float("nan"), "max": float("nan"), "runs": 0}
    return {"median": float(np.median(v)), "min": float(v.min()), "max": float(v.max()), "runs": int(v.size)}


MASS_FORMULAS = {"disk": "m = rho pi r^2 t, I = m r^2/2", "sphere": "m = 4/3 pi r^3 rho, I = 2/5 m r^2"}


def convention_note(conventions, damping: str, runs, extra: str = "") -> str:
    """The sentence every DEM report carries: mass convention(s), damping, DEM throughput."""
    names = [conventions] if isinstance(conventions, str) else list(conventions)
    conv = " and ".join(f"\"{c}\" ({MASS_FORMULAS[c]})" for c in names)
    tp = throughput(runs)
    return (f"Mass convention: dem.mass_convention = {conv}. Damping: {damping}. DEM throughput (summary.json "
            f"dem_disk_steps_per_s): median {tp['median']:.3g} disk-steps/s over {tp['runs']} runs (range "
            f"{tp['min']:.3g} .. {tp['max']:.3g})" + (f"; {extra}" if extra else "") + ".")


# ---- head-on impacts (dem_impact, dem_damped_impact, dem_oblique_impact) ------------------------

@dataclass
class Impact:
    """What one head-on impact run measured (times in s, lengths in m, speeds in m/s)."""
    t_on: float          # contact onset, interpolated inside the step
    t_off: float         # contact end, interpolated inside the step
    max_overlap: float   # peak of the overlap, three-point parabola through the largest samples
    v_before: float      # relative normal approach speed before the contact (> 0)
    v_after: float       # relative normal separation speed after the contact (> 0 on rebound)
    t: np.ndarray        # output times
    overlap: np.ndarray  # overlap at every output step (negative: gap)
    energy: np.ndarray   # dem_kinetic + dem_elastic at every step [J]
    last: dict           # final output row: {"vx", "vy", "omega", "x", "y"} -> array over disks
    run: runner.SolverRun

    @property
    def duration(self) -> float:
        return self.t_off - self.t_on

    @property
    def velocity_ratio(self) -> float:
        return self.v_after / self.v_before


def head_on_impact(lbde, scene, out, wall: bool, settings: dict, r0: float, r1: float = 0.0,
                   force_if_refused: bool = False) -> Impact:
    """Run a normal impact (disk 0 on disk 1 along x, or disk 0 on the wall y = 0) with
    output every step, and locate the contact by the sign changes of the overlap
    delta = r0 + r1 - (x1 - x0) (pair) or r0 - y0 (wall)."""
    run_ = run(lbde, scene, out, settings, force_if_refused=force_if_refused)
    ps = particle_series(run_)
    t = ps["time"]
    if wall:
        overlap = r0 - ps["y"][:, 0]                            # delta = r - s, wall y = 0 (normal +y)
        v = -ps["vy"][:, 0]                                     # approach speed towards the wall
    else:
        overlap = (r0 + r1) - (ps["x"][:, 1] - ps["x"][:, 0])   # delta = r_i + r_j - |x_j - x_i|
        v = ps["vx"][:, 0] - ps["vx"][:, 1]                     # approach speed of the pair
    t_on, k_on = crossing(t, overlap, 0, upward=True)
    if t_on is None:
        raise runner.SolverError(f"{out}: the disks never came into contact")
    t_off, k_off = crossing(t, overlap, k_on, upward=False)
    if t_off is None:
        raise runner.SolverError(f"{out}: the contact did not end within run.steps")
    _, peak = parabolic_peak(t[k_on - 1:k_off + 1], overlap[k_on - 1:k_off + 1])
    ts = timeseries(run_)
    if len(ts["step"]) != len(t):
        raise runner.SolverError(f"{out}: timeseries.csv and particles_series.csv differ in rows")
    last = {k: ps[k][-1] for k in ("x", "y", "vx", "vy", "omega")}
    return Impact(t_on, t_off, peak, float(v[0]), float(-v[-1]), t, overlap,
                  ts["dem_kinetic"] + ts["dem_elastic"], last, run_)


def normal_impact(lbde, scene, out, wall: bool, r0: float, v: float, dt: float, phase: float,
                  contact_steps: float, r1: float = 0.0, rho1: float | None = None, x0: float = 0.0,
                  sets: dict | None = None, free_steps: int = 5, after_steps: int = 8,
                  force_if_refused: bool = False) -> Impact:
    """Head-on impact at relative speed v whose contact starts (free_steps + phase) steps after the
    start: disk 1 (radius r1, density rho1) placed at x0 + r0 + r1 + gap from disk 0 at x0
    (pair scene), or disk 0 at height r0 + gap above the wall y = 0 (wall scene), with
    gap = v dt (free_steps + phase). Runs free_steps + phase + contact_steps + after_steps steps."""
    gap = v * dt * (free_steps + phase)                       # free flight until the onset
    s = {**(sets or {}), "dem.dt": dt,
         "run.steps": int(math.ceil(free_steps + phase + contact_steps)) + after_steps}
    if wall:
        s["particles.0.y"] = r0 + gap
    else:
        s.update({"particles.1.x": x0 + r0 + r1 + gap, "particles.1.radius": r1})
        if rho1 is not None:
            s["particles.1.density"] = rho1
    return head_on_impact(lbde, scene, out, wall, s, r0, 0.0 if wall else r1, force_if_refused)
