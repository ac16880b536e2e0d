#!/usr/bin/python3
"""Granular gas of 1000 elastic frictionless disks: energy conservation and momentum round-off.

Physics
    1000 disks (radii r_mean (1 +/- 0.15), r_mean = 2.53e-4 m: the paper's 30 % size
    dispersion; 2650 kg/m^3, unit thickness) with random velocities (rms 0.05 m/s) interact only
    through the linear normal spring Fn = kn delta of the paper (section 2.1), kn = (kn/d) d,
    d = r_i + r_j (2 r at a wall): no friction (Phi = 0, ks = 0), no dashpot, no local damping,
    no gravity. The exact dynamics conserve the total energy kinetic + elastic; without walls
    the pair forces are equal and opposite and central, so linear and angular momentum are
    conserved too.
    Scenes: gas_box.toml (walled box 32 mm x 32 mm, area fraction 0.2), gas_free.toml (no walls,
    the same gas with a mean drift velocity). case.py writes the particle CSV (seeded).

Reference
    Energy: conserved by the dynamics; velocity Verlet is symplectic and second order, its
    energy error stays bounded for smooth forces (Hairer, Lubich & Wanner, Geometric Numerical
    Integration, 2nd ed. (2006), ch. IX). The contact force has a kink at delta = 0, so each
    collision leaves an energy error of O((dt/t_c)^2) (measured in dem_impact) and the energy
    drifts as these add up; after a fixed number of steps the collisions counted scale with dt.
    Momentum: sum m v conserved exactly by Newton's third law (the engine writes the force on j as
    the exact negation of that on i); angular momentum sum (m x cross v + I omega) exactly by central
    forces (the Verlet kick and drift each preserve it), so only round-off remains.

Measured
    E = dem_kinetic + dem_elastic from timeseries.csv; relative drift |E(end) - E(0)| / E(0) after
    STEPS[mode] steps, against dt = t_c / N (t_c = pi sqrt(m*/kn) of two mean disks), with the
    pair-wise and least-squares observed order; the largest deviation over the run is reported too.
    Free gas: P(t) = sum m v and L(t) = sum (m (x v_y - y v_x) + I omega) from particles_series.csv
    (every 1000 steps, 17 digits); errors max |P(t) - P(0)| / sum m |v| and
    max |L(t) - L(0)| / sum m |x| |v| (origin at the domain centre).

Thresholds (named constants below)
    energy drift at dt = t_c / N_REF after the run <= DRIFT_LIMIT (gate: 1e4 steps; full: 1e5);
    LSQ order of the drift against N >= ORDER_MIN (a second-order scheme; see the docstring of
    ORDER_MIN); momentum and angular momentum errors <= MOMENTUM_LIMIT = 1e-12 (round-off).
    Error budget (harness/budget.py): the judged drift at N_REF with its discretization (time-step)
    error against exact conservation, iteration error "n/a: transient" and the change of the drift
    when the run is repeated with kn/d x (1 + 1e-14) (dt scaled to keep t_c/dt): for a gas of
    1000 disks this is the sensitivity of a chaotic trajectory to a round-off-sized change, an
    upper bound of the round-off floor of the drift (not judged); the momentum figures are exact
    conservation, i.e. round-off themselves, and stand beside the double-precision floor.
"""
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, analysis, budget, dem, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "DEM: granular gas of 1000 elastic disks, energy drift and momentum conservation"
SCENE_BOX, SCENE_FREE = HERE / "gas_box.toml", HERE / "gas_free.toml"
N_DISKS = 1000
R_MEAN, SPREAD = 2.53e-4, 0.15     # radii r_mean (1 +/- SPREAD), uniform (paper: 30 % dispersion)
V_RMS = 0.05                       # m/s
DRIFT = (0.02, -0.01)              # m/s, mean velocity of the free gas (momentum test)
SEED = 20240611
N_SWEEP = {"gate": [10, 20, 40], "full": [10, 20, 40, 80]}   # dt = t_c / N
STEPS = {"gate": 10_000, "full": 100_000}
FREE_STEPS = 20_000                # free gas: a limited time before the gas has spread
N_REF = 20                         # dt = t_c / 20: a typical production step

# --- thresholds, next to the reference they check ----------------------------------------
DRIFT_LIMIT = 1e-3      # relative total-energy drift at dt = t_c / N_REF after the run
ORDER_MIN = 2.0         # drift after a fixed number of steps: a second-order scheme gives O(dt^2) per unit
                        # time, i.e. O(dt^3) (systematic) or O(dt^2.5) (collision errors adding as a random
                        # walk) after n steps; 2.0 is the bound any second-order scheme must beat here
MOMENTUM_LIMIT = 1e-12  # relative, round-off only

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
# The walled gas is chaotic: a change of round-off gives other trajectories, so its energy drift,
# contacts and observed order move by a few percent without any regression: 5 % relative. The free
# gas's momentum and angular momentum are conserved to round-off: their thresholds keep the
# round-off floor (10 % of the 1e-12 limit).
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",), rel=0.05,
                     why="Chaotic gas: 5 % relative; exact conservation figures: 10 % of their "
                         "round-off limits (harness/baseline.py).")

REFERENCE = {
    "description": "Total energy (kinetic + elastic) of 1000 elastic, frictionless disks in a walled box: "
                   "relative drift after a fixed number of steps against dt; linear and angular momentum of "
                   "the same gas without walls: conserved to round-off.",
    "source": "Conservation laws of the contact dynamics (paper 2.1: Fn = kn delta); Hairer, Lubich & Wanner, "
              "Geometric Numerical Integration, 2nd ed., Springer (2006), ch. I and IX (velocity Verlet: "
              "symplectic, second order, exact conservation of linear and angular momentum for central pair "
              "forces)",
}
CASE = Case("dem_gas", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def make_gas(path: Path, size: float, drift=(0.0, 0.0)):
    """Write N_DISKS disks on a jittered grid of the square [0, size]^2 (no overlaps, clear of the edges)."""
    rng = np.random.default_rng(SEED)
    m = int(math.ceil(math.sqrt(N_DISKS)))
    h = size / m
    cells = rng.permutation(m * m)[:N_DISKS]
    r = R_MEAN * (1.0 + SPREAD * rng.uniform(-1.0, 1.0, N_DISKS))
    room = 0.5 * h - r * 1.0001                    # centre may move this far from its cell centre
    x = (cells % m + 0.5) * h + rng.uniform(-1.0, 1.0, N_DISKS) * room * 0.9
    y = (cells // m + 0.5) * h + rng.uniform(-1.0, 1.0, N_DISKS) * room * 0.9
    v = rng.normal(0.0, V_RMS / math.sqrt(2.0), (N_DISKS, 2))
    v -= v.mean(axis=0)
    v += np.asarray(drift)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        f.write("x,y,radius,vx,vy\n")
        for i in range(N_DISKS):
            f.write(f"{x[i]!r},{y[i]!r},{r[i]!r},{v[i, 0]!r},{v[i, 1]!r}\n")
    return r


def body(case):
    box = runner.read_scene(SCENE_BOX)
    box_dem = box["dem"]
    size = box["domain"]["lx"]
    m_mean, _ = dem.mass_properties(box_dem["mass_convention"], R_MEAN, box_dem["density"], box_dem["thickness"])
    kn = box_dem["kn_over_d"] * 2.0 * R_MEAN                        # kn = (kn/d) d, d = 2 r_mean
    t_c = math.pi * math.sqrt(0.5 * m_mean / kn)                 # t_c = pi sqrt(m*/kn), m* = m/2
    radii = make_gas(case.work / "gas_box.csv", size)
    phi = float(np.sum(math.pi * radii**2) / size**2)           # area fraction
    ns, steps = N_SWEEP[case.mode], STEPS[case.mode]
    runs, drift, maxdev, series = [], [], [], {}
    for n in ns:
        r_ = dem.run(case.lbde, SCENE_BOX, case.work / f"box_N{n}",
                        {"dem.particles_csv": str(case.work / "gas_box.csv"), "dem.dt": t_c / n, "run.steps": steps})
        ts = dem.timeseries(r_)
        e = ts["dem_kinetic"] + ts["dem_elastic"]
        drift.append(abs(e[-1] - e[0]) / e[0])
        maxdev.append(float(np.max(np.abs(e - e[0])) / e[0]))
        series[n] = (ts["time"], (e - e[0]) / e[0], ts["contacts"])
        runs.append(r_)
    order = analysis.observed_order(ns, drift)
    rows = report.make_rows(ns, drift, runs, [{"dt_s": t_c / n, "simulated_time_s": r_.summary["time"],
                                               "max_energy_deviation": md, "mean_contacts": float(series[n][2].mean()),
                                               "disk_steps_per_s": r_.summary["dem_disk_steps_per_s"]}
                                              for n, r_, md in zip(ns, runs, maxdev)])
    variants = [{"name": f"walled box: relative energy drift after {steps} steps (N = t_c/dt)", "rows": rows}]
    thr = [th.at_most(f"energy drift |E(end) - E(0)|/E(0) after {steps} steps at dt = t_c/{N_REF}",
                      drift[ns.index(N_REF)], DRIFT_LIMIT),
           th.at_least(f"LSQ observed order of the drift after {steps} steps, N = {ns[0]}..{ns[-1]}", order, ORDER_MIN)]

    # error budget (harness/budget.py): the run at N_REF repeated with kn/d x (1 + eps), t_c/dt kept
    eps = budget.ROUNDOFF_PERTURBATION
    r_ro = dem.run(case.lbde, SCENE_BOX, case.work / f"box_N{N_REF}_roundoff",
                   {"dem.particles_csv": str(case.work / "gas_box.csv"), "dem.dt": t_c / math.sqrt(1.0 + eps) / N_REF,
                    "dem.kn_over_d": box_dem["kn_over_d"] * (1.0 + eps), "run.steps": steps})
    ts_ro = dem.timeseries(r_ro)
    e_ro = ts_ro["dem_kinetic"] + ts_ro["dem_elastic"]
    bud = budget.Budget()
    d_ref = drift[ns.index(N_REF)]
    bud.add(f"walled box: energy drift after {steps} steps", N_REF, d_ref, d_ref,
            "exact conservation (time-step error)", None, abs(abs(e_ro[-1] - e_ro[0]) / e_ro[0] - d_ref))

    # ---- free gas: momentum and angular momentum ---------------------------------------------
    make_gas(case.work / "gas_free.csv", size, DRIFT)
    free = dem.run(case.lbde, SCENE_FREE, case.work / "free",
                      {"dem.particles_csv": str(case.work / "gas_free.csv"), "dem.dt": t_c / N_REF,
                       "run.steps": FREE_STEPS})
    runs.append(free)
    ps = dem.particle_series(free)
    fd = free.summary["scene"]["dem"]
    m, inertia = dem.mass_properties(fd["mass_convention"], radii, fd["density"], fd["thickness"])
    px, py = (m * ps["vx"]).sum(axis=1), (m * ps["vy"]).sum(axis=1)          # P = sum m v
    xc, yc = ps["x"] - 0.5 * size, ps["y"] - 0.5 * size                        # about the domain centre
    ang = (m * (xc * ps["vy"] - yc * ps["vx"]) + inertia * ps["omega"]).sum(axis=1)  # L = sum m r x v + I w
    p_scale = (m * np.hypot(ps["vx"][0], ps["vy"][0])).sum()                  # sum m |v|
    l_scale = (m * np.hypot(xc[0], yc[0]) * np.hypot(ps["vx"][0], ps["vy"][0])).sum()  # sum m |r| |v|
    p_err = np.hypot(px - px[0], py - py[0]) / p_scale
    l_err = np.abs(ang - ang[0]) / l_scale
    ts_free = dem.timeseries(free)
    collisions = float(ts_free["contacts"].mean())
    thr += [th.at_most(f"free gas: max_t |P(t) - P(0)| / sum m|v| over {FREE_STEPS} steps", float(p_err.max()),
                       MOMENTUM_LIMIT),
            th.at_most(f"free gas: max_t |L(t) - L(0)| / sum m|r||v| over {FREE_STEPS} steps", float(l_err.max()),
                       MOMENTUM_LIMIT)]
    for what, err in (("linear momentum max_t |P(t) - P(0)| / sum m|v|", p_err),
                      ("angular momentum max_t |L(t) - L(0)| / sum m|r||v|", l_err)):
        bud.add(f"free gas: {what}", N_REF, float(err.max()), 0.0,
                "exact conservation (the figure is round-off)", None, double_floor=budget.DOUBLE_EPS)
    variants.append(bud.variant(roundoff=f"|drift - drift of the run with kn/d x (1 + {eps:g}), t_c/dt kept| "
                                         "(chaotic gas: an upper bound); double floor: IEEE double eps"))
    variants.append({"name": "free gas (no walls): momentum and angular momentum", "rows": [
        report.make_row(N_REF, float(p_err.max()), None, free, quantity="linear momentum",
                        P0_kg_m_per_s=float(np.hypot(px[0], py[0])), scale=float(p_scale), mean_contacts=collisions),
        report.make_row(N_REF, float(l_err.max()), None, free, quantity="angular momentum",
                        L0_kg_m2_per_s=float(ang[0]), scale=float(l_scale), mean_contacts=collisions)]})
    fig, axes = figures.plt.subplots(1, 2, figsize=(11.5, 4.3))
    for n in ns:
        t, de, _ = series[n]
        axes[0].plot(t, de, "-", lw=0.8, label=f"N = t_c/dt = {n}")
    axes[0].set_xlabel("time [s]")
    axes[0].set_ylabel("(E(t) - E(0)) / E(0) [-]")
    axes[0].set_title(f"total energy over {steps} steps", fontsize=10)
    axes[0].legend(fontsize=8)
    nn = np.asarray(ns, dtype=float)
    axes[1].loglog(nn, np.maximum(drift, figures.TINY), "o-", mfc="none", label=f"drift after {steps} steps "
                   f"(LSQ slope {-order:.2f})")
    axes[1].loglog(nn, np.maximum(maxdev, figures.TINY), "s--", mfc="none", label="max deviation over the run")
    for p_, st in ((2.5, ":"), (3.0, "-.")):
        axes[1].loglog(nn, drift[0] * (nn / nn[0]) ** -p_, "k" + st, lw=0.8, label=f"slope -{p_:g} guide")
    axes[1].plot([N_REF], [DRIFT_LIMIT], "rv", ms=8, label="acceptance limit")
    axes[1].set_xlabel("N = t_c / dt [-]")
    axes[1].set_ylabel("relative energy error [-]")
    axes[1].legend(fontsize=7)
    for a in axes:
        a.grid(True, which="both", alpha=0.3)
    case.add_figure("energy.png", fig,
                    f"Left: relative total energy of the walled gas over {steps} steps "
                 "for each dt. Right: drift at the end and largest deviation against N = t_c/dt, with slope -2.5 "
                 "(random walk of O(dt^2) collision errors, collisions counted proportional to dt) and -3 "
                 "(systematic) guides.")
    fig, ax = figures._new("Free gas: momentum and angular momentum errors")
    tt = ps["time"]
    ax.semilogy(tt, np.maximum(p_err, figures.TINY), "o-", ms=3, label="|P(t) - P(0)| / sum m|v|")
    ax.semilogy(tt, np.maximum(l_err, figures.TINY), "s-", ms=3, label="|L(t) - L(0)| / sum m|r||v|")
    ax.axhline(MOMENTUM_LIMIT, color="r", lw=0.8, ls="--", label="limit 1e-12")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("relative error [-]")
    ax.legend(fontsize=8)
    case.add_figure("momentum.png", fig,
                    "Free gas (no walls): relative errors of total linear and angular "
                 "momentum against time (floor 1e-17 = exactly zero); round-off only.")

    tp = dem.throughput(runs[:len(ns)])
    params = {"disks": N_DISKS, "radii": f"{R_MEAN:g} m x (1 +/- {SPREAD:g}), uniform", "area fraction": phi,
              "box": f"{size:g} m x {size:g} m, 4 walls", "v_rms": f"{V_RMS:g} m/s", "seed": SEED,
              "kn/d": f"{box_dem['kn_over_d']:g} N/m^2", "friction, ks": "none (Phi = 0, ks/kn = 0)",
              "t_c (two mean disks)": f"{t_c:.4g} s", "N = t_c/dt": str(ns), "steps": steps,
              "free gas: steps, dt, mean velocity": f"{FREE_STEPS}, t_c/{N_REF}, {DRIFT} m/s"}
    notes = [
        dem.convention_note(box_dem["mass_convention"], "none (dem.restitution = 1, dem.local_damping = 0, no friction)",
                               runs[:len(ns)], f"1000-disk runs on one thread: median {tp['median']:.3g} "
                               "disk-steps/s is the engine's throughput for a dilute gas"),
        "Energy drift: the kink of the contact force at delta = 0 makes each collision leave an energy error of "
        "order (dt/t_c)^2 with a sign that depends on where in the step the contact starts and ends (dem_impact); "
        "over many collisions these add partly as a random walk, so one realisation of the gas gives a noisy "
        "order. The drift at dt = t_c/N_REF is the acceptance check; the order must beat ORDER_MIN.",
        "Momentum: Newton's third law is exact in the engine (the force on j is the negation of that on i, "
        "gathered in a fixed order), so only the rounding of sum m v remains; likewise for the angular momentum of "
        "central forces. The masses are recomputed here from the radii and the mass convention.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
