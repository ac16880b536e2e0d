"""Tables of the HET report: parameters, erosion-law fits, performance, study runs, result.json variants."""
from __future__ import annotations

from pathlib import Path

from analysis import erosion, rundata

from .common import de_steps_per_s, force_ratio, get, label, last, num, run_damping


def extra_row(run_dir: Path) -> dict:
    r = rundata.load_run(run_dir, need_snapshots=False, allow_diverged=True)  # diverged runs: study points
    m, s, ts = r.meta, r.summary, r.timeseries
    me = ts["removed_mass"]
    frac = float(me[-1] / float(m["M0"])) if me.size else float("nan")
    tau0 = float(erosion.shear_stress(float(m["d_h"]), float(m["dP"]), float(m["L"])))  # eq. 10
    fr = ts["removed_mass"] / float(m["M0"])
    t25, t50 = (erosion.time_to_fraction(ts["time"], fr, lv) for lv in (0.25, 0.5))
    return {"run": r.name, "status": s.get("status"), "C/d [N/m]": float(m["cohesion_over_d"]),
            "dP [Pa]": float(m["dP"]), "local damping": float(run_damping(r)),
            "tau0 [Pa]": tau0, "tau0 t/(C/d)": force_ratio(m),
            "simulated time [s]": float(s.get("time") or (ts["time"][-1] if ts["time"].size else 0)),
            "final Me/M0": frac, "t(Me/M0=0.25) [s]": t25 if t25 is not None else "never",
            "t(Me/M0=0.5) [s]": t50 if t50 is not None else "never",
            "removed grains": last(ts, "removed_count"), "bonds broken": last(ts, "bonds_broken"),
            "bonds created": get(s, "dem", "bonds_created"),
            "_t": ts["time"], "_fraction": fr}


def parameters(runs) -> dict:
    a = runs[0]
    m, s = a.run.meta, a.run.summary
    sc = s.get("scene", {})
    p = {
        "cohesions C/d = Cs/d = -Cn/d [N/m]": ", ".join(f"{x.cohesion:g}" for x in runs),
        "pressure drop dP [Pa]": ", ".join(sorted({f"{x.dP:g}" for x in runs})),
        "sample length L [m]": a.L, "sample x_in, x_out [m]": f"{float(m['x_in']):g}, {float(m['x_out']):g}",
        "channel height H [m]": a.H, "initial hole diameter d_h [m]": a.d_h,
        "initial sample mass M0 [kg] (per run)": ", ".join(f"{x.m0:.5g}" for x in runs),
        "disk density rho_s [kg/m^3]": float(m["rho_s"]), "disk thickness t [m]": a.thickness,
        "dry density of the sample rho_d = M0/(L (H - d_h) t) [kg/m^3]": ", ".join(f"{x.rho_d:.5g}" for x in runs),
        "mean disk diameter d_mean [m]": a.d_mean,
        "pipe area A = 2 L t [m^2]": a.area,
        "initial wall shear tau0 = (d_h/2) dP / L [Pa] (eq. 10)":
            ", ".join(f"{float(erosion.shear_stress(x.d_h, x.dP, x.L)):.4g}" for x in runs),
        "tau0 t / (C/d) (grain shear force / bond strength)": ", ".join(f"{force_ratio(x.run.meta):.3g}" for x in runs),
    }
    pk = m.get("packing") if isinstance(m.get("packing"), dict) else {}
    for key, name in (("packing_fraction", "packing fraction of the sample before drilling (pack.py)"),
                      ("coordination_number", "coordination number before drilling (contacts per disk)"),
                      ("n", "disks packed"), ("seed", "packing seed"), ("r_mean", "mean radius r_mean [m]"),
                      ("dispersion", "radius dispersion (radii uniform in r_mean (1 +/- dispersion))"),
                      ("procedure", "packing procedure")):
        if key in pk:
            p[name] = pk[key]
    for k in ("radius_factor", "h"):
        if k in m:
            p[f"meta {k}"] = m[k]
    for k, v in sorted(m.items()):
        if k not in rundata.META_REQUIRED and k not in ("radius_factor", "h") and not isinstance(v, (dict, list)):
            p[f"meta {k}"] = v
    for key, path in (("lambda", ("collision", "lambda")), ("collision model", ("collision", "model")),
                      ("nu [m^2/s]", ("fluid", "nu")), ("rho0 [kg/m^3]", ("fluid", "rho0")),
                      ("domain lx [m]", ("domain", "lx")), ("domain ly [m]", ("domain", "ly")),
                      ("lattice h [m]", ("domain", "h")), ("kn/d [N/m^2]", ("dem", "kn_over_d")),
                      ("ks/kn", ("dem", "ks_over_kn")), ("friction angle [deg]", ("dem", "friction_deg")),
                      ("mass convention", ("dem", "mass_convention")),
                      ("local damping", ("dem", "local_damping")),
                      ("bond tolerance [m]", ("dem", "bond_tolerance")),
                      ("run time [s]", ("run", "time")),
                      ("coupling radius_factor", ("coupling", "radius_factor"))):
        v = get(sc, *path)
        if v is not None:
            p[key] = v
    for key, v in (("LB dt [s]", s.get("dt")), ("DE dt [s]", get(s, "dem", "dt")),
                   ("DE substeps per LB step", get(s, "dem", "substeps")),
                   ("lattice nx x ny", f"{get(s, 'lattice', 'nx')} x {get(s, 'lattice', 'ny')}"
                    if get(s, "lattice", "nx") else None),
                   ("Mach (solver estimate)", get(s, "lattice", "mach")),
                   ("disks (per run)",
                    ", ".join(str(get(x.run.summary, "dem", "particles", default="–")) for x in runs)),
                   ("bonds created (per run)", ", ".join(str(get(x.run.summary, "dem", "bonds_created", default="–"))
                                                        for x in runs))):
        if v is not None:
            p[key] = v
    return p


STEP_PARTS = ("map", "collide_stream", "forces", "dem")  # summary.json step_parts_s (Coupler::timers)


def step_shares(summary: dict) -> str:
    """Share of each part of a coupled step in its timed wall time, e.g. "12 / 50 / 30 / 8 %"."""
    t = summary.get("step_parts_s")
    if not isinstance(t, dict):
        return "–"
    total = sum(float(t.get(k, 0.0)) for k in STEP_PARTS)
    return " / ".join(f"{100.0 * float(t.get(k, 0.0)) / total:.0f}" for k in STEP_PARTS) + " %" if total > 0 else "–"


def performance_rows(runs) -> list:
    rows = []
    for a in runs:
        s = a.run.summary
        rows.append([label(a), str(s.get("status")), num(s.get("time")), num(s.get("wall_time_s")),
                     str(s.get("steps", "–")), num(s.get("steps_per_s")), num(s.get("mlups")),
                     str(s.get("dem_steps", "–")), num(de_steps_per_s(s)), num(s.get("dem_disk_steps_per_s")),
                     step_shares(s)])
    return rows
