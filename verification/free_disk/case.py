#!/usr/bin/python3
"""A free disk accelerated by a uniform flow: it reaches the fluid velocity, its trajectory is the
DE integration of the coupled forces with no jumps beyond what the two-step average allows, and the
sub-cycled result converges as the number of DE sub-steps n grows.

Physics
    free_disk.toml: a disk (R = 8 h, 2650 kg/m^3) at rest in a fully periodic box of fluid moving
    uniformly at U0 (lattice 0.004, Re = 0.64). The fluid drags it along until both move at the same
    velocity; in the periodic box the slip decays on the time scale of the slowest box mode,
    L^2 / (4 pi^2 nu) = 6.5 s, and the run lasts about four of them.
    free_disk_contact.toml: the same disk in a faster flow (lattice 0.01) carried into a fixed disk
    8 h downstream and 0.2 R off axis: a frictionless contact (normal law of paper 2.1), so the DE
    step matters. (With Coulomb friction the stick/slip switches make the trajectory a non-smooth
    function of dt_DE: with 20 deg the change stalled at ~3e-5 R from n = 8 on.)

Reference
    (1) Reaching the fluid: slip (u_f - v) / U0 at the end, u_f = fluid momentum / fluid mass.
    (2) Newton with the coupled forces (paper 2.3): with the hydrodynamic force held over the n
        sub-steps and no contact, m (v(t+dt) - v(t)) = F_applied dt and I (omega(t+dt) - omega(t)) =
        T_applied dt exactly, F_applied being the two-step average of the link forces (paper 2.2).
    (3) Jumps: covering or uncovering a node changes the link force abruptly; the two-step average
        splits such a jump over two steps, so the largest step-to-step change of the applied force
        is about half that of the per-step force (1/2 for isolated events).
    (4) Sub-cycling without contact is exact (velocity Verlet integrates a constant force exactly):
        n = 1 and n = 4 give the same trajectory to round-off.
    (5) With a contact, the trajectory converges with n at the order of velocity Verlet (2).

Thresholds
    (1) slip <= SLIP_LIMIT = 1e-3; (2) max |m dv - F dt| / max |F dt| <= NEWTON_LIMIT = 1e-9 (and the
    same for the rotation); (3) max |dF_applied| / max |dF_step| <= JUMP_RATIO_LIMIT = 0.75;
    (4) max |x_1 - x_4| / R <= EXACT_LIMIT = 1e-12; (5) observed order of max_t |x_n - x_2n| over
    n = 2..32 >= ORDER_MIN = 1.5.
    Error budget (harness/budget.py): transient runs (iteration error "n/a: transient"). (1) the slip
    against the reference v = u_f (what is left of the decay plus the discretization), its round-off
    floor from the run repeated with U0 x (1 + 1e-14) (one more 25000-step run, 2 s);
    (2), (4) exact in exact arithmetic: round-off figures beside the double floor; (5) the
    discretization error of the n = 32 trajectory by Richardson extrapolation with the observed
    order, |x_16 - x_32| / (2^p - 1) (Roache 1998, eq. 5.4.1), and its round-off floor
    max_t |x_32 - x_32 of the run with U0 x (1 + 1e-14)| / R; round-off <= 1 % of the
    discretization error.
"""
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, analysis, budget, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "Free disk carried by a uniform flow: terminal velocity, smooth trajectory, sub-cycling"
SCENE = HERE / "free_disk.toml"
CONTACT = HERE / "free_disk_contact.toml"
SLIP_LIMIT = 1e-3
NEWTON_LIMIT = 1e-9
JUMP_RATIO_LIMIT = 0.75
EXACT_LIMIT = 1e-12
ORDER_MIN = 1.5
SUBSTEPS = [2, 4, 8, 16, 32]
TRANSIENT = 200  # steps left out of the jump statistics (the impulsive start)

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",))

REFERENCE = {
    "description": "Velocity of a free disk accelerated by the flow in a periodic box against the fluid's "
                   "mean velocity; its velocity increments against the applied (two-step averaged) "
                   "hydrodynamic impulse; the step-to-step jumps of the applied force against those of the "
                   "per-step force; the trajectory against the number of DE sub-steps, without and with a "
                   "contact.",
    "source": "Paper sections 2.2 (two-step average) and 2.3 (sub-cycling dt = n dt_DE); velocity Verlet "
              "(Swope, Andersen, Berens & Wilson, J. Chem. Phys. 76 (1982) 637), second order; momentum "
              "conservation of the periodic box",
}
CASE = Case("free_disk", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def load(run):
    p = runner.read_csv(run.out / "particles_series.csv")
    f = runner.read_csv(run.out / "hydro_forces.csv")
    disk = p["id"] == 0
    return {**{k: p[k][disk] for k in ("step", "x", "y", "vx", "vy", "omega")},
            "f": {k: v[f["disk"] == 0] for k, v in f.items()}, "ts": runner.read_csv(run.out / "timeseries.csv")}


def body(case):
    sc = runner.read_scene(SCENE)
    pd = sc["particles"][0]
    R, rho_s = pd["radius"], sc["dem"]["density"]
    U0 = sc["fluid"]["velocity"][0]
    m = rho_s * math.pi * R**2 * 1.0      # "disk" mass convention, thickness 1 m (dem.thickness)
    inertia = 0.5 * m * R**2              # I = m r^2 / 2
    thr_list, variants, notes = [], [], []
    threads = case.threads or 1

    def run(scene, tag, sets):
        return runner.run_scene(case.lbde, scene, case.work / tag, sets, threads=threads, load_fields=False)

    main = run(SCENE, "avg_on", {"coupling.average_two_steps": True})
    raw = run(SCENE, "avg_off", {"coupling.average_two_steps": False})
    dt = main.summary["dt"]
    res = {}
    for tag, r in (("two-step average (paper 2.2)", main), ("no average", raw)):
        d = load(r)
        ts = d["ts"]
        u_f = ts["momentum_x"][-1] / ts["mass"][-1]  # fluid nodes only
        slip = (u_f - d["vx"][-1]) / U0
        f = d["f"]                                   # rows: steps 1..N
        fx_app, fx_step, tq_app = f["fx"], f["fx_step"], f["torque"]
        dv = np.diff(d["vx"])                        # v(s) - v(s-1), s = 1..N
        dw = np.diff(d["omega"])
        newton = np.max(np.abs(m * dv - fx_app * dt)) / np.max(np.abs(fx_app * dt))
        newton_rot = np.max(np.abs(inertia * dw - tq_app * dt)) / max(np.max(np.abs(tq_app * dt)), 1e-300)
        w = slice(TRANSIENT, None)
        jump_app = np.max(np.abs(np.diff(fx_app[w])))
        jump_step = np.max(np.abs(np.diff(fx_step[w])))
        acc = dv / dt
        rough = float(np.sqrt(np.mean(np.diff(acc[w], 2) ** 2)) / np.mean(np.abs(acc[w])))
        res[tag] = {"run": r, "d": d, "slip": slip, "u_f": u_f, "newton": newton, "newton_rot": newton_rot,
                    "jump_ratio": jump_app / jump_step, "rough": rough}
    rows = []
    for tag, v in res.items():
        row = report.make_row(int(round(2 * R / sc["domain"]["h"])), abs(v["slip"]), None, v["run"],
                              variant=tag, v_final_m_s=float(v["d"]["vx"][-1]), u_fluid_m_s=float(v["u_f"]),
                              newton_residual=float(v["newton"]), newton_rot_residual=float(v["newton_rot"]),
                              jump_ratio=float(v["jump_ratio"]), acceleration_roughness=v["rough"])
        rows.append(row)
    variants.append({"name": "free disk in a uniform flow, 25000 LB steps (error: final slip / U0)", "rows": rows})
    a = res["two-step average (paper 2.2)"]
    thr_list.append(th.at_most("(1) final slip (u_f - v) / U0", abs(a["slip"]), SLIP_LIMIT))
    thr_list.append(th.at_most("(2) max |m dv - F_applied dt| / max |F dt| (translation)", a["newton"], NEWTON_LIMIT))
    thr_list.append(th.at_most("(2) max |I domega - T_applied dt| / max |T dt| (rotation)", a["newton_rot"], NEWTON_LIMIT))
    thr_list.append(th.at_most("(3) max step-to-step change of the applied force / that of the per-step force",
                               a["jump_ratio"], JUMP_RATIO_LIMIT))

    # (4) sub-cycling without contact: exact
    short = {n: load(run(SCENE, f"exact_n{n}", {"coupling.substeps": n, "run.steps": 2000})) for n in (1, 4)}
    exact = float(np.max(np.hypot(short[1]["x"] - short[4]["x"], short[1]["y"] - short[4]["y"])) / R)
    thr_list.append(th.at_most("(4) no contact: max |x(n = 1) - x(n = 4)| / R over 2000 steps", exact, EXACT_LIMIT))

    # (5) sub-cycling with a contact
    con = {n: run(CONTACT, f"contact_n{n}", {"coupling.substeps": n}) for n in SUBSTEPS}
    traj = {n: load(r) for n, r in con.items()}
    diffs = [float(np.max(np.hypot(traj[n]["x"] - traj[2 * n]["x"], traj[n]["y"] - traj[2 * n]["y"]))) / R
             for n in SUBSTEPS[:-1]]
    order = analysis.observed_order(SUBSTEPS[:-1], diffs)
    thr_list.append(th.at_least(f"(5) contact: observed order of max_t |x_n - x_2n| over n = {SUBSTEPS[0]}.."
                                f"{SUBSTEPS[-1]}", order, ORDER_MIN))
    rows = report.make_rows(SUBSTEPS[:-1], diffs, [con[n] for n in SUBSTEPS[:-1]],
                            [{"dt_DE_s": con[n].summary["coupling"]["dt_dem"]} for n in SUBSTEPS[:-1]])
    variants.append({"name": "disk against a fixed disk: sub-steps n (error: max_t |x_n - x_2n| / R)", "rows": rows})

    # error budget (harness/budget.py): transient runs; round-off from U0 x (1 + eps)
    eps, bud = budget.ROUNDOFF_PERTURBATION, budget.Budget()
    u_ro = [U0 * (1.0 + eps)] + list(sc["fluid"]["velocity"][1:])
    d_ro = load(run(SCENE, "avg_on_roundoff", {"coupling.average_two_steps": True, "fluid.velocity": u_ro}))
    slip_ro = abs(abs((d_ro["ts"]["momentum_x"][-1] / d_ro["ts"]["mass"][-1] - d_ro["vx"][-1]) / (U0 * (1.0 + eps)))
                  - abs(a["slip"]))
    bud.add("(1) final slip |u_f - v| / U0", None, abs(a["slip"]), abs(a["slip"]),
            "reference v = u_f (decay left + discretization)", None, slip_ro)
    bud.add("(2) max |m dv - F_applied dt| / max |F dt|", None, a["newton"], 0.0,
            "exact: Newton with the applied force (the figure is round-off)", None, double_floor=budget.DOUBLE_EPS)
    bud.add("(2) max |I domega - T_applied dt| / max |T dt|", None, a["newton_rot"], 0.0,
            "exact: Newton with the applied torque (the figure is round-off)", None, double_floor=budget.DOUBLE_EPS)
    bud.add("(4) no contact: max |x(n = 1) - x(n = 4)| / R", None, exact, 0.0,
            "exact: constant force over the sub-steps (the figure is round-off)", None, double_floor=budget.DOUBLE_EPS)
    n_f = SUBSTEPS[-1]
    c_ro = load(run(CONTACT, f"contact_n{n_f}_roundoff", {"coupling.substeps": n_f, "fluid.velocity":
                [v * (1.0 + eps) for v in runner.read_scene(CONTACT)["fluid"]["velocity"]]}))
    ro_traj = float(np.max(np.hypot(c_ro["x"] - traj[n_f]["x"], c_ro["y"] - traj[n_f]["y"]))) / R
    bud.add(f"(5) contact: trajectory error of n = {n_f}, max_t |x_{n_f} - x_inf| / R", n_f,
            diffs[-1] / (2.0**order - 1.0), diffs[-1] / (2.0**order - 1.0),
            f"Richardson |x_{n_f // 2} - x_{n_f}| / (2^p - 1), p = {order:.3f} (observed)", None, ro_traj)
    thr_list.append(bud.roundoff_threshold())
    variants.append(bud.variant(roundoff=f"|figure - figure of the run with U0 x (1 + {eps:g})| "
                                         "double floor: IEEE double eps"))

    # figures
    d = a["d"]
    t = d["step"] * dt
    fig, ax = figures._new("Free disk velocity")
    ax.plot(t, d["vx"] * 1e3, lw=1.2, label="disk v_x, two-step average")
    ax.plot(t, res["no average"]["d"]["vx"] * 1e3, lw=0.8, ls="--", label="disk v_x, no average")
    ts = d["ts"]
    ax.plot(ts["time"], ts["momentum_x"] / ts["mass"] * 1e3, "k:",
            label="fluid mean velocity (momentum / mass)")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("velocity [mm/s]")
    ax.legend(fontsize=8)
    case.add_figure("velocity.png", fig,
                    f"Disk velocity against the fluid's mean velocity; final "
                 f"slip {a['slip']:.2e} U0.")
    fig, ax = figures._new("Hydrodynamic force, steps 3000-3400")
    f = d["f"]
    sel = (f["step"] >= 3000) & (f["step"] < 3400)
    ax.plot(f["time"][sel], f["fx_step"][sel] * 1e6, color="0.6", lw=0.7, label="per LB step (fx_step)")
    ax.plot(f["time"][sel], f["fx"][sel] * 1e6, lw=1.2, label="applied: two-step average (fx)")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("F_x [uN]")
    ax.legend(fontsize=8)
    case.add_figure("force.png", fig,
                    "Force on the free disk over 400 LB steps: the per-step force "
                 "jumps when a node is covered or uncovered; the applied (averaged) force jumps half as much. "
                 f"Ratio of the largest jumps: {a['jump_ratio']:.3f}.")
    fig, ax = figures._new("Contact: trajectories for n sub-steps")
    for n in SUBSTEPS:
        tr = traj[n]
        ax.plot((tr["x"] - tr["x"][0]) / R, (tr["y"] - tr["y"][0]) / R, lw=0.9, label=f"n = {n}")
    ax.set_xlabel("(x - x0) / R [-]")
    ax.set_ylabel("(y - y0) / R [-]")
    ax.legend(fontsize=8)
    case.add_figure("contact.png", fig,
                    "Path of the free disk carried into the fixed disk, for each "
                 "number of DE sub-steps per LB step.")
    case.add_figure("convergence.png", figures.convergence_figure(
        [{"label": "max_t |x_n - x_2n| / R", "N": SUBSTEPS[:-1], "error": diffs, "order": order}],
        xlabel="DE sub-steps per LB step n [-]", ylabel="trajectory change / R [-]", guide_order=2.0,
        title="Sub-cycling convergence with a contact"),
                    "Change of the trajectory when n doubles (log-log), "
                 "with the velocity Verlet slope -2 guide.")
    case.add_figure("work_precision.png", figures.work_precision_figure(
        [{"label": "contact run, n = 2..16", "wall": [con[n].summary["wall_time_s"] for n in SUBSTEPS[:-1]],
          "error": diffs}], ylabel="max_t |x_n - x_2n| / R [-]", title="Work-precision of the sub-cycling"),
                    "Trajectory change against the wall time of the run "
                 "with n sub-steps (the DE cost grows with n, the LB cost does not).")

    params = {"R": f"{R:g} m (8 h)", "disk density": f"{rho_s:g} kg/m^3", "box": f"{sc['domain']['lx']:g} m, periodic",
              "U0": f"{U0:g} m/s", "nu": f"{sc['fluid']['nu']:g} m^2/s", "Re = 2 R U0 / nu": 2 * R * U0 / sc["fluid"]["nu"],
              "dt_LB": f"{dt:g} s", "LB steps": int(main.summary["steps"]), "contact sub-steps": str(SUBSTEPS),
              "contact radius_factor": 0.75}
    notes += [
        f"Sub-cycling without a contact: the trajectories with n = 1 and n = 4 differ by {exact:.2e} R: the hydrodynamic "
        "force is held constant over the sub-steps, which velocity Verlet integrates exactly.",
        "Acceleration roughness (rms of the second difference of the disk's acceleration over its mean): "
        + ", ".join(f"{k}: {v['rough']:.3f}" for k, v in res.items())
        + ". The slow oscillation of the velocity is the acoustic mode of the periodic box excited by the "
        "impulsive start (period L / c_s), not a coupling artefact.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr_list, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
