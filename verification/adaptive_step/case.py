#!/usr/bin/python3
"""Adaptive LB step: a change of dt in flight (h, nu fixed) carries the state exactly.

Physics
    run.max_mach / run.step_changes make the LB step dt = n dt_unit with an integer n that changes
    during a run (Model::set_lb_step). At a change by s = dt'/dt the populations are rebuilt in the
    new units: rho' - rho_ref = s^2 (rho - rho_ref) (the physical pressure kept), u' = s u, the
    non-equilibrium parts scaled by (lambda+'/lambda+) s (even) and (lambda-'/lambda-) s^2 (odd),
    lambda+ - 1/2 proportional to dt, TRT's Lambda kept (the halfway bounce-back wall does not move);
    the DE step never changes, only the DE sub-steps per LB step.

Reference
    Dupuis & Chopard, Phys. Rev. E 67, 066707 (2003) and Lagrava et al., J. Comput. Phys. 231 (2012)
    (the rescaling of populations between time steps); Thuerey et al., Computers & Fluids (2006)
    (an adaptive LB step); Ginzburg, Verhaeghe & d'Humieres, Commun. Comput. Phys. 3, 427 (2008)
    (steady TRT solutions depend on Lambda, not on lambda+, at fixed physical numbers);
    Taylor & Green, Proc. R. Soc. A 158 (1937) (the decaying vortex).

Measured (each against the same scene run at a fixed step)
    (a) Poiseuille (TRT, Lambda = 0.36), step halved at 2 s and restored at 3.5 s, and halved only:
        the steady field against the fixed step's, max |du| / u_max.
    (b) Taylor-Green vortex across four changes (n = 4 -> 2 -> 1 -> 3 -> 4): relative L2 error of
        u against the analytic decay, beside the fixed-step runs at n = 4 and n = 1; and the fluid
        mass over the run (a periodic box: deviations scale about the mean density).
    (c) Disk drag (the disk_drag scene at D/h = 10, TRT): step halved at 6 s and restored at 12 s:
        C_D (force over the last acoustic period, T = 80 s) against the fixed-step run.
    (d) A disk settling in a closed box (coupled LB-DE): trajectories under a schedule of changes
        and under run.max_mach = 0.005 against fixed steps n = 4 and n = 1.

Thresholds (named constants below)
    (a) max |du| / u_max <= ROUNDOFF = 1e-11 (halved and restored; halved only)
    (b) error(adaptive) <= max(error(n = 4), error(n = 1)); |mass change| / mass <= MASS_LIMIT = 1e-12
    (c) |C_D(adaptive) - C_D(fixed)| / C_D <= CD_LIMIT = 5e-5 (a tenth of disk_drag's settling limit)
    (d) max_t |y(adaptive) - y(n = 1)| <= max_t |y(n = 4) - y(n = 1)| (within the temporal error of
        the fixed step), for the schedule and for the Mach bound; the Mach-bounded run holds
        u/C <= 0.005 at every look and changes its step at least once.
    Error budget (harness/budget.py): fixed-time runs (iteration error "n/a"). (a), (b) mass and (c)
    are zero in exact arithmetic (a steady TRT field and C_D do not depend on the step history;
    mass is conserved): (a) and (b) mass stand beside the double floor, (c) is what is left of the
    acoustic transient the change excites, plus round-off; (b) the adaptive run's L2 error against
    the analytic decay, its round-off floor from the run repeated with U x (1 + 1e-14) (<= 1 % of
    the error); (d) the adaptive runs' deviation from n = 1 beside the temporal error of the fixed
    step, max |y(n = 4) - y(n = 1)|.
"""
import json
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, budget, figures, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "Adaptive LB step: the state carried across a change of dt"
POISEUILLE = HERE.parent / "poiseuille" / "poiseuille.toml"
TAYLOR_GREEN = HERE / "taylor_green.toml"
DISK_DRAG = HERE.parent / "disk_drag" / "disk_drag.toml"
SETTLING = HERE / "settling_disk.toml"

# --- thresholds, next to the reference they check ----------------------------------------
ROUNDOFF = 1e-11    # (a) a steady TRT field depends on Lambda only: the same to round-off
MASS_LIMIT = 1e-12  # (b) relative mass change of a periodic box over the run (round-off)
CD_LIMIT = 5e-5     # (c) a tenth of disk_drag's SETTLE_LIMIT (5e-4): invisible to its C_D check
MACH_BOUND = 0.005  # (d) the Mach bound of the settling disk (its fixed-step u/C reaches 0.009)

BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",))
REFERENCE = {
    "description": "Runs whose LB step changes in flight (run.step_changes, run.max_mach) against the "
                   "same scenes at a fixed step: steady fields (Poiseuille), a decaying Taylor-Green "
                   "vortex against its analytic solution, the drag of a disk, and a settling disk's "
                   "trajectory against the temporal error of the fixed step.",
    "source": "Dupuis & Chopard, PRE 67, 066707 (2003); Lagrava et al., JCP 231 (2012); Thuerey et al., "
              "Computers & Fluids (2006); Ginzburg, Verhaeghe & d'Humieres, CiCP 3, 427 (2008); "
              "Taylor & Green, Proc. R. Soc. A 158 (1937)",
}
CASE = Case("adaptive_step", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def schedule(*changes) -> list:
    """run.step_changes from (time [s], n) pairs (an array of inline tables on the command line)."""
    return [{"time": float(t), "n": int(n)} for t, n in changes]


def run(case, scene, name, sets, load_fields=True):
    return runner.run_scene(case.lbde, scene, case.work / name, sets, threads=case.threads,
                            load_fields=load_fields)


def series(r, name):
    return runner.read_csv(r.out / name)


# (a) Poiseuille ---------------------------------------------------------------------------------
POIS_SETS = {"domain.ny": 16, "collision.model": "trt", "collision.magic": 0.36, "run.time": 5.0,
             "run.dt_divisions": 2}
POIS_UNSETS = ("run.steady_tol", "run.check_every", "run.max_steps")


def poiseuille(case):
    out = {}
    for name, extra in [("fixed", {}), ("halved_restored", {"run.step_changes": schedule((2.0, 1), (3.5, 2))}),
                        ("halved", {"run.step_changes": schedule((2.0, 1))})]:
        r = runner.run_raw(case.lbde, POISEUILLE, case.work / f"poiseuille_{name}",
                           {**POIS_SETS, **extra}, threads=case.threads or 1, unsets=POIS_UNSETS)
        if r.rc != 0:
            raise runner.SolverError(f"poiseuille {name}: exit {r.rc}: {r.line}")
        lat = r.summary["lattice"]
        out[name] = (r, runner.Fields.from_csv(r.out / "fields_final.csv", int(lat["nx"]), int(lat["ny"])))
    ref = out["fixed"][1]
    umax = float(np.abs(ref.ux).max())
    diff = {k: float(np.abs(f.ux - ref.ux).max() / umax) for k, (_, f) in out.items() if k != "fixed"}
    return out, diff


# (b) Taylor-Green ---------------------------------------------------------------------------------
TG_RUNS = [("n = 4 (fixed)", {}), ("n = 1 (fixed)", {"run.step_changes": schedule((0.0, 1))}),
           ("adaptive 4-2-1-3-4", {"run.step_changes": schedule((0.004, 2), (0.008, 1), (0.012, 3), (0.016, 4))})]


def tg_error(r, scene):
    f = r.fields
    U, nu = scene["fluid"]["taylor_green"], scene["fluid"]["nu"]
    a, b = 2 * math.pi / scene["domain"]["lx"], 2 * math.pi / scene["domain"]["ly"]
    decay = math.exp(-nu * (a * a + b * b) * r.summary["time"])  # Taylor & Green (1937)
    ux = U * np.sin(a * f.x) * np.cos(b * f.y) * decay
    uy = -U * (a / b) * np.cos(a * f.x) * np.sin(b * f.y) * decay
    return float(math.sqrt((((f.ux - ux) ** 2 + (f.uy - uy) ** 2).sum()) / ((ux ** 2 + uy ** 2).sum())))


def taylor_green(case):
    scene = runner.read_scene(TAYLOR_GREEN)
    rows = []
    for label, sets in TG_RUNS:
        r = run(case, TAYLOR_GREEN, "tg_" + label.split()[0] + label.split()[-1].strip("()"), sets)
        ts = series(r, "timeseries.csv")
        m = np.asarray(ts["mass"])
        rows.append({"label": label, "run": r, "error": tg_error(r, scene), "ts": ts,
                     "mass_change": float(np.abs(m - m[0]).max() / m[0])})
    return scene, rows


# (c) Disk drag ------------------------------------------------------------------------------------
DD_N = 10
DD_LAMBDA = 0.575          # disk_drag's lambda at D/h = 10 (u = 0.05 lattice: diffusive scaling)
DD_SETS = {"domain.nx": 22 * DD_N, "collision.model": "trt", "collision.lambda": DD_LAMBDA,
           "collision.magic": (DD_LAMBDA - 0.5) ** 2, "coupling.substeps": 2, "run.time": 80.0}


def drag_coefficient(r, scene):
    """C_D = 2 F_x / (rho U_mean^2 D), the force averaged over the last acoustic period 4 L / c_s."""
    f = series(r, "hydro_forces.csv")
    t, fx = np.asarray(f["time"]), np.asarray(f["fx"])
    h = r.summary["lattice"]["h"]
    cs = h / r.summary["dt"] / math.sqrt(3.0)  # the final step's sound speed
    period = 4.0 * (scene["domain"]["lx"] - h) / cs
    T = r.summary["time"]
    u_mean = 2.0 / 3.0 * scene["boundary"]["left"]["velocity"][0]
    d = 2.0 * scene["particles"][0]["radius"]
    coef = 2.0 / (scene["fluid"]["rho0"] * u_mean ** 2 * d)
    return coef * fx[t >= T - period].mean(), coef * fx[(t >= T - 2 * period) & (t < T - period)].mean(), t, coef * fx


def disk_drag(case):
    scene = runner.read_scene(DISK_DRAG)
    res = {}
    for name, extra in [("fixed", {}), ("halved_restored", {"run.step_changes": schedule((6.0, 1), (12.0, 2))}),
                        ("halved", {"run.step_changes": schedule((6.0, 1))})]:
        r = run(case, DISK_DRAG, "drag_" + name, {**DD_SETS, **extra}, load_fields=False)
        cd, cd_prev, t, c = drag_coefficient(r, scene)
        res[name] = {"run": r, "cd": cd, "settle": abs(cd - cd_prev) / cd, "t": t, "c": c}
    return res


# (d) Settling disk --------------------------------------------------------------------------------
SD_RUNS = [("n = 4 (fixed)", {}), ("n = 1 (fixed)", {"run.step_changes": schedule((0.0, 1))}),
           ("schedule 4-2-1-3-4", {"run.step_changes": schedule((0.2, 2), (0.4, 1), (0.6, 3), (0.8, 4))}),
           (f"max_mach = {MACH_BOUND}", {"run.max_mach": MACH_BOUND})]


def settling(case):
    res = []
    for k, (label, sets) in enumerate(SD_RUNS):
        r = run(case, SETTLING, f"settle_{k}", sets, load_fields=False)
        p = series(r, "particles_series.csv")
        ts = series(r, "timeseries.csv")
        res.append({"label": label, "run": r, "t": np.asarray(p["time"]), "y": np.asarray(p["y"]), "ts": ts})
    grid = np.linspace(0.0, min(x["t"][-1] for x in res), 400)
    for x in res:
        x["yi"] = np.interp(grid, x["t"], x["y"])
    fine = res[1]["yi"]
    for x in res:
        x["dev"] = float(np.abs(x["yi"] - fine).max())  # m, against the finest fixed step
    return grid, res


def body(case):
    pois, pdiff = poiseuille(case)
    tg_scene, tg = taylor_green(case)
    dd = disk_drag(case)
    grid, sd = settling(case)

    thr, variants = [], []
    # (a)
    for k, label in [("halved_restored", "halved at 2 s, restored at 3.5 s"), ("halved", "halved at 2 s")]:
        thr.append(th.at_most(f"(a) Poiseuille TRT Lambda = 0.36, {label}: max |du| / u_max against the fixed step",
                              pdiff[k], ROUNDOFF))
    variants.append({"name": "(a) Poiseuille, N = 16, TRT Lambda = 0.36: steady field against the fixed step",
                     "rows": [{"run": k, "max_du_over_umax": pdiff.get(k, 0.0),
                               "steps": int(r.summary["steps"]), "changes": int((r.summary.get("adaptive_step") or {}).get("changes", 0)),
                               "wall_time_s": float(r.summary["wall_time_s"])} for k, (r, _) in pois.items()]})
    # (b)
    e_fixed = max(tg[0]["error"], tg[1]["error"])
    thr.append(th.at_most("(b) Taylor-Green across 4 changes: L2 error of u / the larger fixed-step error (n = 4, n = 1)",
                          tg[2]["error"] / e_fixed, 1.0))
    thr.append(th.at_most("(b) Taylor-Green across 4 changes: max |mass - mass(0)| / mass(0)", tg[2]["mass_change"], MASS_LIMIT))
    variants.append({"name": "(b) Taylor-Green vortex, 32 x 32, TRT: relative L2 error of u at t = 0.02 s",
                     "rows": [{"run": x["label"], "error": x["error"], "mass_change": x["mass_change"],
                               "steps": int(x["run"].summary["steps"]), "wall_time_s": float(x["run"].summary["wall_time_s"])}
                              for x in tg]})
    # (c)
    cd0 = dd["fixed"]["cd"]
    thr.append(th.at_most("(c) disk drag D/h = 10, halved at 6 s and restored at 12 s: |C_D - C_D(fixed)| / C_D at 80 s",
                          abs(dd["halved_restored"]["cd"] - cd0) / cd0, CD_LIMIT))
    variants.append({"name": "(c) Disk drag, D/h = 10, TRT: C_D over the last acoustic period at T = 80 s",
                     "rows": [{"run": k, "C_D": v["cd"], "rel_change_vs_fixed": abs(v["cd"] - cd0) / cd0,
                               "settle": v["settle"], "steps": int(v["run"].summary["steps"]),
                               "wall_time_s": float(v["run"].summary["wall_time_s"])} for k, v in dd.items()]})
    # (d)
    temporal = sd[0]["dev"]
    for x in sd[2:]:
        thr.append(th.at_most(f"(d) settling disk, {x['label']}: max |y - y(n = 1)| / max |y(n = 4) - y(n = 1)|",
                              x["dev"] / temporal, 1.0))
    ad = sd[3]["run"].summary.get("adaptive_step") or {}
    thr.append(th.at_most(f"(d) settling disk, max_mach = {MACH_BOUND}: largest u/C at the looks / the bound",
                          float(ad.get("mach_max_at_looks", float("inf"))) / MACH_BOUND, 1.0))
    thr.append(th.at_least(f"(d) settling disk, max_mach = {MACH_BOUND}: step changes", int(ad.get("changes", 0)), 1))
    variants.append({"name": "(d) Settling disk (coupled), R/h = 5: trajectory against the finest fixed step",
                     "rows": [{"run": x["label"], "max_dy_vs_n1_m": x["dev"], "y_final_m": float(x["y"][-1]),
                               "steps": int(x["run"].summary["steps"]),
                               "n_min": int((x["run"].summary.get("adaptive_step") or {}).get("n_min", 0)),
                               "wall_time_s": float(x["run"].summary["wall_time_s"])} for x in sd]})

    # error budget (harness/budget.py)
    bud, eps = budget.Budget(), budget.ROUNDOFF_PERTURBATION
    for k in ("halved_restored", "halved"):
        bud.add(f"(a) Poiseuille, {k}: max |du| / u_max against the fixed step", 16, pdiff[k], 0.0,
                "exact: steady TRT field depends on Lambda only", "n/a: fixed-time runs", double_floor=budget.DOUBLE_EPS)
    tg_ro = run(case, TAYLOR_GREEN, "tg_adaptive_roundoff",
                {**TG_RUNS[2][1], "fluid.taylor_green": tg_scene["fluid"]["taylor_green"] * (1.0 + eps)})
    tg_scene_ro = {**tg_scene, "fluid": {**tg_scene["fluid"], "taylor_green": tg_scene["fluid"]["taylor_green"] * (1.0 + eps)}}
    bud.add("(b) Taylor-Green, adaptive 4-2-1-3-4: relative L2 error of u", 32, tg[2]["error"], tg[2]["error"],
            "analytic decay (Taylor & Green 1937)", None, abs(tg_error(tg_ro, tg_scene_ro) - tg[2]["error"]))
    bud.add("(b) Taylor-Green, adaptive: max |mass - mass(0)| / mass(0)", 32, tg[2]["mass_change"], 0.0,
            "exact: mass conserved", None, double_floor=budget.DOUBLE_EPS)
    bud.add("(c) disk drag, halved and restored: |C_D - C_D(fixed)| / C_D", DD_N, abs(dd["halved_restored"]["cd"] - cd0) / cd0,
            0.0, "exact: steady C_D independent of the step history (the figure is transient left + round-off)",
            "n/a: fixed-time runs")
    for x in sd[2:]:
        bud.add(f"(d) settling disk, {x['label']}: max |y - y(n = 1)| [m]", None, x["dev"], temporal,
                "temporal error of the fixed step: max |y(n = 4) - y(n = 1)|", None)
    thr.append(bud.roundoff_threshold())
    variants.append(bud.variant(roundoff=f"(b) |error - error of the run with U x (1 + {eps:g})|; double floor: IEEE "
                                         "double eps"))
    # Figures
    fig, ax = figures._new("Taylor-Green vortex: kinetic energy and LB step")
    for x in tg:
        ts = x["ts"]
        ax.semilogy(ts["time"], ts["kinetic_energy"], label=x["label"])
    U, nu = tg_scene["fluid"]["taylor_green"], tg_scene["fluid"]["nu"]
    a = 2 * math.pi / tg_scene["domain"]["lx"]
    t = np.asarray(tg[0]["ts"]["time"])
    ke0 = tg[0]["ts"]["kinetic_energy"][0]
    ax.semilogy(t, ke0 * np.exp(-2 * nu * 2 * a * a * t), "k:", label="analytic exp(-2 nu (a^2 + b^2) t)")
    figures.label_axes(ax, "t [s]", "kinetic energy per unit depth [J/m]", "Taylor-Green vortex: decay across changes")
    case.add_figure("taylor_green.png", fig, "Kinetic energy of the Taylor-Green vortex at fixed steps and across four "
                    "changes of the LB step, against the analytic decay (dotted).")
    fig, ax = figures._new(None)
    for k, v in dd.items():
        ax.plot(v["t"], v["c"], lw=0.8, label=k)
    ax.set_ylim(cd0 - 0.2, cd0 + 0.2)
    figures.label_axes(ax, "t [s]", "C_D = 2 F_x / (rho U_mean^2 D) [-]", "Disk drag: C_D with the step halved and restored")
    case.add_figure("disk_drag.png", fig, "C_D against time: fixed step, halved at 6 s and restored at 12 s (returns to "
                    "the fixed step's C_D once the acoustic transient of the change has decayed), and halved only (a "
                    "smaller Mach number: the compressibility error changes).")
    fig, (ax1, ax2) = figures.plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    for x in sd:
        ax1.plot(grid, (x["yi"] - sd[1]["yi"]) * 1e6, label=x["label"])
        ts = x["ts"]
        ax2.plot(ts["time"], ts["max_mach"], label=x["label"])
    ax2.axhline(MACH_BOUND, color="k", ls=":", label="bound")
    figures.label_axes(ax1, "", "y - y(n = 1) [um]", "Settling disk: trajectory against the finest fixed step")
    figures.label_axes(ax2, "t [s]", "u/C (largest fluid speed / lattice speed) [-]", "")
    case.add_figure("settling_disk.png", fig, "A disk settling in a closed box: height against the run at the finest fixed "
                    "step (top) and the Mach number u/C (bottom), fixed steps n = 4 and n = 1, a schedule of changes "
                    "and a Mach-bounded run.")
    fig, ax = figures._new("Work against precision")
    ax.loglog([x["run"].summary["wall_time_s"] for x in tg], [x["error"] for x in tg], "o-", label="Taylor-Green: L2 error")
    ax.loglog([x["run"].summary["wall_time_s"] for x in sd[:2] + sd[3:]],
              [max(x["dev"], 1e-12) / (sd[0]["dev"] or 1) for x in sd[:2] + sd[3:]], "s-",
              label="settling disk: max|y - y(n=1)| / max|y(n=4) - y(n=1)|")
    figures.label_axes(ax, "wall time [s]", "error [-]", "Work against precision")
    case.add_figure("work_precision.png", fig, "Error against solver wall time: the Taylor-Green runs, and the settling "
                    "disk's deviation from the finest fixed step (the n = 1 run itself at the floor).")

    case.parameters = {
        "Poiseuille": "poiseuille.toml at N = 16, TRT Lambda = 0.36, run.time = 5 s, run.dt_divisions = 2",
        "Taylor-Green": "taylor_green.toml: 32 x 32, U = 1 mm/s, nu = 1e-6 m^2/s, TRT lambda = 0.8, Lambda = 0.09, "
                        "T = 0.02 s, run.dt_divisions = 4",
        "disk drag": f"disk_drag.toml at D/h = {DD_N}, TRT lambda = {DD_LAMBDA}, Lambda = {(DD_LAMBDA - 0.5) ** 2:g}, "
                     "coupling.substeps = 2, T = 80 s",
        "settling disk": "settling_disk.toml: 50 x 150 nodes, R/h = 5, rho_s = 1500 kg/m^3, g = 0.2 m/s^2, "
                         "coupling.substeps = 4, T = 1 s",
    }
    case.thresholds = thr
    case.variants = variants
    case.notes = [
        "Why TRT with Lambda fixed: a steady TRT solution in lattice units depends on Lambda = (lambda+ - 1/2)"
        "(lambda- - 1/2) only (Ginzburg et al. 2008), so with Lambda kept the halved step gives the same steady "
        "field to round-off (a). BGK has Lambda = (lambda - 1/2)^2, which changes with the step: its walls, and "
        "so permeabilities and drag, would move with dt.",
        "(c) 'halved only' differs from the fixed step by "
        f"{abs(dd['halved']['cd'] - cd0) / cd0:.2%}: at half the step the Mach number u/C halves and the "
        "compressibility error (of order M^2) changes; that difference is the error a Mach bound controls, not "
        "an error of the change. Halved and restored, C_D returns to the fixed step's once the acoustic mode "
        "the change excites has decayed (it is damped slowly between the Zou-He sides).",
        "(d) The DE step is the same in every run (dt_DE = the scene's step / 4); only the LB steps and the "
        "DE sub-steps per LB step change.",
    ]


if __name__ == "__main__":
    sys.exit(CASE.main(body))
