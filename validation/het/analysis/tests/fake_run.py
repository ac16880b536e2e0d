"""Synthetic HET run directories, with the files `lbde run` + run_het.py write, for testing the
analysis and the report without the solver.

The sample is a jittered triangular packing of polydisperse disks (30 % dispersion) filling
[x_in, x_out] x [0, H], drilled along the axis (disks with |y - H/2| < d_h/2 removed). The hole then
widens by the 2D-slot HET law of Bonelli & Brivois (2008) (analysis.bonelli): a disk is eroded (taken
out, motion 3) when R(t) passes its centre; the disks in the layer next to each wall
(|y - H/2| > H/2 - WALL_LAYER x d) stay, stuck to the walls, so Me/M0 levels off below 1. The discrete
grains make Me(t) a staircase, as in a real run. Fluid fields are a plausible plane-Poiseuille
flow in the open hole and the chambers, masked by the disks.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from analysis import bonelli

GEOMETRY = dict(lx=0.03, H=0.01, x_in=0.005, x_out=0.025, d_mean=5.06e-4, d_h=0.2 * 0.03 / 3)
RHO_S = 2650.0
WALL_LAYER = 1.0  # disks within this many mean diameters of a wall are never eroded
DT_LB = 5.0e-4


def packing(seed: int = 7, g=GEOMETRY, d_mean: float | None = None):
    """(x, y, r) of the drilled sample."""
    rng = np.random.default_rng(seed)
    d = d_mean or g["d_mean"]
    a = 1.02 * d
    L = g["x_out"] - g["x_in"]
    xs, ys = [], []
    row = 0
    y = 0.5 * d
    while y <= g["H"] - 0.5 * d + 1e-12:
        off = 0.5 * a * (row % 2)
        x = g["x_in"] + 0.5 * d + off
        while x <= g["x_out"] - 0.5 * d + 1e-12:
            xs.append(x)
            ys.append(y)
            x += a
        row += 1
        y += a * math.sqrt(3.0) / 2.0
    x = np.array(xs) + rng.uniform(-0.2, 0.2, len(xs)) * d   # strong jitter: no layered structure,
    y = np.array(ys) + rng.uniform(-0.45, 0.45, len(ys)) * d  # grains leave one by one
    r = 0.5 * d * (1.0 + 0.3 * rng.uniform(-1.0, 1.0, x.size)) * 0.85
    keep = np.abs(y - 0.5 * g["H"]) >= 0.5 * g["d_h"]
    assert L > 0
    return x[keep], y[keep], r[keep]


def _csv(path: Path, header, rows):
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(f"{v:.17g}" if isinstance(v, float) else str(v) for v in row) + "\n")


def make_fake_run(out, cohesion: float = 0.25, k_d: float = 200.0, tau_c: float = 0.002,
                  dP: float = 0.2, t_end: float = 3.0, monitor_dt: float = 0.005,
                  series_dt: float = 0.05, fields_dt: float = 0.75, seed: int = 7,
                  thickness: float = 1.0, meta_drop=(), fields=True,
                  d_mean: float | None = None, pressure_share: float | None = None) -> Path:
    """Write one synthetic run directory; returns its path. tau_c >= d_h dP / (2 L) erodes nothing.
    pressure_share f: also pressure_columns.csv at the particle series' times, stations x_in and
    x_out, with p = dP (1 +- f) / 2 on the fluid nodes of the hole (|y - H/2| <= R(t) + 2 d_mean), so that the
    measured drop across the sample is f dP; elsewhere p is 1 Pa off, and every fifth node is covered
    (fluid 0, p 0): a drop taken outside the hole or over covered nodes is wrong."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    g = GEOMETRY
    L, H, d_h = g["x_out"] - g["x_in"], g["H"], g["d_h"]
    d_mean = d_mean or g["d_mean"]
    x, y, r = packing(seed, d_mean=d_mean)
    n = x.size
    mass = RHO_S * math.pi * r**2 * thickness  # disk mass convention m = rho_s pi r^2 t
    m0 = float(mass.sum())
    rho_d = m0 / (L * (H - d_h) * thickness)
    dist = np.abs(y - 0.5 * H)
    r0 = 0.5 * d_h
    t_rm = np.array([bonelli.time_to_radius(q, r0, k_d, tau_c, dP, L, rho_d) for q in dist])
    t_rm[dist > 0.5 * H - WALL_LAYER * d_mean] = math.inf  # stuck to the walls

    steps_end = int(round(t_end / DT_LB))
    step_of = lambda t: int(round(t / DT_LB))  # noqa: E731
    mon = np.arange(0, steps_end + 1, max(1, step_of(monitor_dt)))
    order = np.argsort(t_rm)
    # removal at the first LB step after the grain detaches
    rm_step = np.where(np.isfinite(t_rm), np.ceil(np.minimum(t_rm, 1e9) / DT_LB), np.inf)

    rows = []
    for s in mon:  # noqa: B007
        gone = rm_step <= s
        rows.append([float(s), s * DT_LB, 0.0, 0.0, 0.0, 0.0, 1e-3, 0.02, float(n - gone.sum()),
                     float(3 * (n - gone.sum())), float(3 * gone.sum()), float(n - gone.sum()),
                     float(gone.sum()), float(mass[gone].sum())])
    _csv(out / "timeseries.csv", ["step", "time", "mass", "momentum_x", "momentum_y", "kinetic_energy",
                                  "max_velocity", "max_mach", "contacts", "bonds", "bonds_broken",
                                  "particles_active", "removed_count", "removed_mass"], rows)
    rem, total = [], 0.0
    for i in order:
        if not np.isfinite(rm_step[i]) or rm_step[i] > steps_end:
            break
        total += mass[i]
        rem.append([int(rm_step[i]), rm_step[i] * DT_LB, int(i), float(mass[i]), float(g["lx"] - 1e-4),
                    float(y[i]), float(total)])
    _csv(out / "removed.csv", ["step", "time", "id", "mass", "x", "y", "removed_mass_total"], rem)
    series = []
    for s in np.arange(0, steps_end + 1, max(1, step_of(series_dt))):
        for i in range(n):
            series.append([int(s), s * DT_LB, i, float(x[i]), float(y[i]), 0.0, 0.0, 0.0,
                           3 if rm_step[i] <= s else 0])
    _csv(out / "particles_series.csv", ["step", "time", "id", "x", "y", "vx", "vy", "omega", "motion"],
         series)
    if pressure_share is not None:
        hp = 2.5e-4
        yn = (np.arange(int(round(H / hp))) + 0.5) * hp
        prow = []
        for s in np.arange(0, steps_end + 1, max(1, step_of(series_dt))):
            R = max(min(bonelli.radius(s * DT_LB, r0, k_d, tau_c, dP, L, rho_d), 0.5 * H), r0)
            for st, (xs_, sign) in enumerate(((g["x_in"], 1.0), (g["x_out"], -1.0))):
                for jj, yy in enumerate(yn):
                    fluid = jj % 5 != 2
                    p = 0.5 * dP * (1.0 + sign * pressure_share) + (0.0 if abs(yy - 0.5 * H) <= R + 2.0 * d_mean else 1.0)
                    prow.append([int(s), s * DT_LB, st, xs_, float(yy), p if fluid else 0.0, 1 if fluid else 0])
        _csv(out / "pressure_columns.csv", ["step", "time", "station", "x", "y", "p", "fluid"], prow)
    final = [[i, float(x[i]), float(y[i]), float(r[i])] + [0.0] * 10
             + [0 if rm_step[i] <= steps_end else 3, 3 if rm_step[i] <= steps_end else 0] for i in range(n)]
    _csv(out / "particles_final.csv", ["id", "x", "y", "radius", "vx", "vy", "omega", "theta", "fx", "fy",
                                       "torque", "hfx", "hfy", "htorque", "bonds", "motion"], final)
    if fields:
        h = 2.5e-4
        nx, ny = int(round(g["lx"] / h)), int(round(H / h))
        xn, yn = (np.arange(nx) + 0.5) * h, (np.arange(ny) + 0.5) * h
        X, Y = np.meshgrid(xn, yn)
        for s in list(np.arange(0, steps_end, max(1, step_of(fields_dt)))) + ["final"]:
            st = steps_end if s == "final" else int(s)
            R = min(bonelli.radius(st * DT_LB, r0, k_d, tau_c, dP, L, rho_d), 0.5 * H)
            R = max(R, r0)
            in_sample = (X >= g["x_in"]) & (X <= g["x_out"])
            half = np.where(in_sample, R, 0.5 * H)
            eta = np.clip(1.0 - ((Y - 0.5 * H) / half) ** 2, 0.0, None)
            ux = 5e-3 * eta * (0.5 * H / half)
            alive = rm_step > st
            solid = np.zeros(X.shape, dtype=bool)
            for i in np.flatnonzero(alive):
                solid |= (X - x[i]) ** 2 + (Y - y[i]) ** 2 <= r[i] ** 2
            ux[solid] = 0.0
            p = dP * (1.0 - X / g["lx"])
            name = "fields_final.csv" if s == "final" else f"fields_{st:09d}.csv"
            _csv(out / name, ["x", "y", "ux", "uy", "rho", "p", "solid"],
                 [[float(X.flat[k]), float(Y.flat[k]), float(ux.flat[k]), 0.0, 1.0 + p.flat[k] * 3e-4,
                   float(p.flat[k]), int(solid.flat[k])] for k in range(X.size)])
    summary = {"status": "ok", "time": steps_end * DT_LB, "steps": steps_end, "wall_time_s": 12.5,
               "steps_per_s": steps_end / 12.5, "mlups": 1.7, "dt": DT_LB, "dem_steps": 4 * steps_end,
               "kind": "coupled",
               "dem": {"dt": DT_LB / 4, "substeps": 4, "particles": n, "bonds_created": 3 * n},
               "coupling": {"substeps": 4, "radius_factor": 0.8, "thickness": thickness},
               "lattice": {"h": 5e-5, "nx": 600, "ny": 200, "dt": DT_LB, "tau": 1.1},
               "scene": {"domain": {"lx": g["lx"], "ly": H, "h": 5e-5},
                         "dem": {"density": RHO_S, "thickness": thickness, "mass_convention": "disk",
                                 "cn_over_d": -cohesion, "cs_over_d": cohesion, "kn_over_d": 150e6,
                                 "ks_over_kn": 0.4, "friction_deg": 20.0},
                         "boundary": {"left": {"type": "pressure", "pressure": dP},
                                      "right": {"type": "pressure", "pressure": 0.0}},
                         "collision": {"model": "bgk", "lambda": 1.1},
                         "fluid": {"nu": 1e-6, "rho0": 1000.0}}}
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    meta = {"cohesion_over_d": cohesion, "dP": dP, "T": steps_end * DT_LB, "seed": seed, "L": L, "x_in": g["x_in"], "x_out": g["x_out"],
            "H": H, "d_h": d_h, "M0": m0, "rho_s": RHO_S, "thickness": thickness, "radius_factor": 0.8,
            "h": 5e-5, "synthetic": {"k_d": k_d, "tau_c": tau_c, "rho_d": rho_d},
            "packing": {"seed": 7, "n": int(len(x)), "packing_fraction": 0.8, "coordination_number": 3.5,
                        "procedure": "synthetic jittered triangular packing"}}
    for k in meta_drop:
        meta.pop(k, None)
    (out / "het_meta.json").write_text(json.dumps(meta, indent=2))
    return out


PAPER_COHESIONS = (0.25, 1.01, 2.53)
FAKE_TAU_C = {0.25: 0.002, 1.01: 0.004, 2.53: 0.006}  # Pa: higher cohesion, higher tau_c


def make_fake_set(root, k_d: float = 200.0, **kw) -> list:
    """Three runs, one per paper cohesion, same k_d, tau_c growing with C/d."""
    root = Path(root)
    return [make_fake_run(root / f"C{c:g}", cohesion=c, k_d=k_d, tau_c=FAKE_TAU_C[c], **kw)
            for c in PAPER_COHESIONS]
