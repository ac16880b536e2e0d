"""Bond failures of a HET run (bond_breaks.csv): where and when the grain-to-wall and grain-to-grain bonds fail."""
from __future__ import annotations

from pathlib import Path

import numpy as np


NEAR_HOLE = 2.0  # bond failures within this many mean diameters of the initial hole walls count as "at the hole"


def read_bond_breaks(run_dir: Path) -> dict | None:
    """bond_breaks.csv of a run (step, time, i, j, wall, shear, x, y; j = -1 for a disk-wall bond)."""
    path = Path(run_dir) / "bond_breaks.csv"
    if not path.exists():
        return None
    lines = path.read_text().splitlines()[1:]
    a = np.array([[float(v) for v in ln.split(",")] for ln in lines if ln.strip()]).reshape(-1, 8)
    return {"t": a[:, 1], "wall": a[:, 3] < 0, "shear": a[:, 5] > 0.5, "x": a[:, 6], "y": a[:, 7]}


def bond_mechanism(a) -> dict | None:
    """Where and when bonds fail: the grain-to-wall bonds against the grain-to-grain ones."""
    b = read_bond_breaks(a.run.path)
    if b is None:
        return None
    x_in, L = float(a.run.meta["x_in"]), float(a.L)
    wall, grain = b["wall"], ~b["wall"]
    t25 = a.times_to.get(0.25)
    first_wall = float(b["t"][wall].min()) if wall.any() else None
    t_sorted = np.sort(b["t"])
    dem = (a.run.summary.get("scene") or {}).get("dem") or {}
    kn_d = dem.get("kn_over_d")
    early = wall & (b["t"] <= (t25 if t25 is not None else np.inf))
    # Failures near the initial hole walls: within NEAR_HOLE mean diameters of the hole band
    # |y - H/2| < d_h/2, against that band's share of the sample's height (H - d_h).
    before = b["t"] <= (t25 if t25 is not None else np.inf)
    near = np.abs(b["y"] - 0.5 * a.H) < 0.5 * a.d_h + NEAR_HOLE * a.d_mean
    return {"breaks": int(b["t"].size), "wall_breaks": int(wall.sum()), "grain_breaks": int(grain.sum()),
            "breaks_before_t25": int(before.sum()),
            "near_hole_share": float(near[before].mean()) if before.any() else None,
            "near_hole_band_share": min(1.0, 2.0 * NEAR_HOLE * a.d_mean / (a.H - a.d_h)),
            "first_wall_s": first_wall, "t25": t25,
            "wall_before_t25": int(early.sum()),
            "wall_upstream_half_before_t25": int((early & (b["x"] < x_in + 0.5 * L)).sum()),
            "t90_s": float(t_sorted[int(0.9 * (t_sorted.size - 1))]) if t_sorted.size else None,
            # tensile breaking elongation of a bond, |Cn| / kn = (C/d) / (kn/d) (paper 2.1)
            "break_elongation_m": a.cohesion / float(kn_d) if kn_d else None,
            "bonds_created": (a.run.summary.get("dem") or {}).get("bonds_created")}
