#!/usr/bin/python3
"""Drag and lift on a fixed disk in a channel: the Schaefer & Turek (1996) benchmark 2D-1.

Physics
    Steady laminar flow (Re = U_mean D / nu = 20) past a disk of diameter D = 0.1 m centred at
    (0.2, 0.2) in a 2.2 m x 0.41 m channel, parabolic inflow of peak Um = 0.3 m/s (U_mean = 2 Um/3),
    nu = 1e-3 m^2/s, rho = 1 kg/m^3 (scene disk_drag.toml). The disk is a `motion = "fixed"` particle:
    the LB-DE coupling maps it on the lattice and returns the momentum-exchange force
    F = sum over links (f_k(t+) + f_opp(k)(t+1)) e_k (Ladd 1994; Mei et al. 2002; paper eq. 7 for
    simple bounce-back), read from hydro_forces.csv (coupling.thickness = 1 m: force per unit depth).

Reference
    Schaefer & Turek (1996), "Benchmark computations of laminar flow around a cylinder", Notes on
    Numerical Fluid Mechanics 52, 547-566, test case 2D-1, with the reference values of John &
    Matthies (2001), Int. J. Numer. Meth. Fluids 37, 885 (FEATFLOW, converged digits):
        C_D = 5.57953523384, C_L = 0.010618948146, dp = p(0.15, 0.2) - p(0.25, 0.2) = 0.11752016697 Pa,
    C_D = 2 F_x / (rho U_mean^2 D), C_L = 2 F_y / (rho U_mean^2 D).

Measured
    For D/h = N = 10, 20 (gate), 40 (full) and 80 (full --extended, i.e. ci/report --full), with both disk boundaries (coupling.bounce_back):
    simple (Ladd's bounce-back, paper eq. 6, the wall at the link middle) and bouzidi (interpolated
    bounce-back, Bouzidi, Firdaouss & Lallemand 2001, the wall at the exact circle crossing):
    the relative errors of C_D, C_L and dp, the observed order, the wall time.

    Lattice Mach number. The peak inflow speed in lattice units is u = Um dt / h, set through
    lambda: dt = (lambda - 1/2) h^2 / (3 nu) (paper 2.2). u = 0.5 / N up to N = 20 (diffusive
    scaling, lambda = 0.55) and u = 0.025 beyond (acoustic scaling, lambda = 0.6 at N = 40, 0.7 at
    N = 80); Ma = u sqrt(3) <= 0.087. At u = 0.1 the drag is ~3 % high at N = 10-20 (weak
    compressibility: the lattice force scales with the local density, O(Ma^2)).

    Steady state. Both Zou-He sides reflect sound: the impulsive start rings as a quarter-wave
    acoustic mode of period T_ac = 4 L / c_s (velocity side closed, pressure side open), damped only
    slowly. The force is therefore averaged over the last acoustic period of a fixed run time
    T = 20 s (about two flow-through times); the change of that mean against the period before is
    the reported `settle`. The pressures come from fields averaged over one more period
    (output.mean_last), extrapolated to the disk surface (see surface_pressure).

Thresholds (named constants below, next to the reference)
    simple:  C_D error <= 5 % at N = 20, <= 2.5 % at N = 40 (full mode)
    bouzidi: C_D error <= 1 % at N = 20, <= 0.5 % at N = 40 (full mode)
    every run settled: |mean over last period - mean over the period before| / C_D <= SETTLE_LIMIT
    C_L and dp are reported with their errors (no threshold).
    Error budget (harness/budget.py): every C_D with its discretization error (against the reference)
    and its iteration error: the means of the last PERIODS = 7 acoustic periods oscillate as they
    converge, so their remaining change comes from the geometric rate of the envelope of their
    changes (max over pairs); iteration error <= 1 % of the discretization error for every run.
    No round-off runs here (reported as not measured).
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

TITLE = "Disk in a channel: drag, lift and pressure drop (Schaefer & Turek 2D-1)"
SCENE = HERE / "disk_drag.toml"
RESOLUTIONS = {"gate": [10, 20], "full": [10, 20, 40]}  # N = D / h; N = 40 costs ~1.5 min per scheme
EXTENDED = [80]          # with --extended: ~10-15 min per scheme on one core
RUN_TIME = 20.0          # s of physical time per run
SETTLE_LIMIT = 5e-4      # a tenth of the tightest C_D threshold
PERIODS = 7              # acoustic periods whose means give the iteration error (6 changes: 3 envelope pairs)
PRESSURE_REACH = 0.25    # x D: the stretch of fluid nodes the surface pressure is fitted on

# --- reference (John & Matthies 2001 digits of Schaefer & Turek 1996, test 2D-1) --------------
CD_REF = 5.57953523384
CL_REF = 0.010618948146
DP_REF = 0.11752016697   # Pa, p(0.15, 0.2) - p(0.25, 0.2)

# --- thresholds: {scheme: {N: max relative C_D error}} ------------------------------------------
CD_LIMITS = {"simple": {20: 0.05, 40: 0.025}, "bouzidi": {20: 0.01, 40: 0.005}}

SCHEMES = [("bouzidi", "Bouzidi interpolated bounce-back"), ("simple", "simple bounce-back (Ladd)")]

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",))

REFERENCE = {
    "description": "Drag coefficient C_D = 2 F_x/(rho U_mean^2 D), lift coefficient C_L = 2 F_y/(rho "
                   "U_mean^2 D) of the momentum-exchange force on the fixed disk, and the pressure "
                   "difference between the front and rear points of the disk, against the benchmark "
                   "reference values, for D/h = N cells across the disk and both disk boundary schemes.",
    "source": "Schaefer & Turek, Notes Numer. Fluid Mech. 52 (1996) 547, test 2D-1; reference digits of "
              "John & Matthies, Int. J. Numer. Meth. Fluids 37 (2001) 885; Bouzidi, Firdaouss & "
              "Lallemand, Phys. Fluids 13 (2001) 3452; Ladd, J. Fluid Mech. 271 (1994) 285; Mei, Yu, "
              "Shyy & Luo, Phys. Rev. E 65 (2002) 041203",
}
CASE = Case("disk_drag", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def u_lattice(n: int) -> float:
    """Peak inflow speed in lattice units: diffusive scaling up to N = 20, acoustic beyond."""
    return 0.5 / n if n <= 20 else 0.025


def lattice_params(n: int, geo: dict) -> dict:
    h = geo["D"] / n
    u = u_lattice(n)
    dt = u * h / geo["Um"]                         # u = Um dt / h
    lam = 0.5 + 3.0 * geo["nu"] * dt / h**2        # dt = (lambda - 1/2) h^2 / (3 nu), paper 2.2
    cs = h / dt / math.sqrt(3.0)                   # c_s = C / sqrt(3), paper after eq. 4
    period = 4.0 * (geo["lx"] - h) / cs            # quarter-wave mode between the Zou-He columns
    return {"h": h, "u": u, "dt": dt, "lambda": lam, "cs": cs, "period": period,
            "window": int(round(period / dt))}


def surface_pressure(f: runner.Fields, xs: float, ys: float, side: int, reach: float) -> float:
    """Pressure at the surface point (xs, ys): along each of the two node rows bracketing ys, a
    least-squares quadratic through the fluid nodes within `reach` of xs on the fluid side (side -1:
    x < xs, +1: x > xs; at least the three nearest) is evaluated at xs; the rows are then
    interpolated linearly in y. A fixed physical reach (not a fixed node count) smooths the
    two-node zig-zag the lattice pressure shows next to the disk."""
    y = f.y[:, 0]
    j1 = int(np.searchsorted(y, ys))
    vals = []
    for j in (j1 - 1, j1):
        x, p, solid = f.x[j, :], f.p[j, :], f.solid[j, :]
        idx = np.where(~solid & ((x < xs) if side < 0 else (x > xs)))[0]
        idx = idx[np.argsort(np.abs(x[idx] - xs))]
        idx = idx[: max(3, int(np.sum(np.abs(x[idx] - xs) <= reach)))]
        c = np.polyfit(x[idx], p[idx], 2)
        vals.append(float(np.polyval(c, xs)))
    t = (ys - y[j1 - 1]) / (y[j1] - y[j1 - 1])
    return (1.0 - t) * vals[0] + t * vals[1]


def measure(run, n, lp, geo) -> dict:
    forces = runner.read_csv(run.out / "hydro_forces.csv")
    w = lp["window"]
    q = 0.5 * geo["rho"] * geo["Umean"] ** 2 * geo["D"] * geo["thickness"]  # C = F / q
    fx, fy = forces["fx"], forces["fy"]                                      # two-step averaged (paper 2.2)
    cd, cl = fx[-w:].mean() / q, fy[-w:].mean() / q
    cd_prev = fx[-2 * w:-w].mean() / q
    # iteration error: the means of the last PERIODS acoustic periods converge while oscillating
    # (the ringing beats with the window); their remaining change from the geometric rate of the
    # envelope of their changes (harness/budget.envelope_tail_estimate)
    k = min(PERIODS, len(fx) // w)
    means = [fx[len(fx) - (i + 1) * w:len(fx) - i * w].mean() / q for i in reversed(range(k))]
    remaining, rate = budget.envelope_tail_estimate(means)
    lat = run.summary["lattice"]
    mean = runner.Fields.from_csv(run.out / "fields_mean.csv", int(lat["nx"]), int(lat["ny"]))
    reach = PRESSURE_REACH * geo["D"]
    dp = surface_pressure(mean, 0.15, 0.2, -1, reach) - surface_pressure(mean, 0.25, 0.2, +1, reach)
    return {"error": abs(cd / CD_REF - 1.0), "C_D": float(cd), "C_L": float(cl),
            "C_L_err": abs(cl / CL_REF - 1.0), "dp_Pa": dp, "dp_err": abs(dp / DP_REF - 1.0),
            "settle": abs(cd - cd_prev) / cd, "iteration_error": remaining / cd, "envelope_rate": rate,
            "lambda": lp["lambda"], "u_lattice": lp["u"],
            "t": forces["time"], "cd_t": fx / q}


def run_one(case, scheme, n, geo, time=RUN_TIME, tag="", extra=None):
    lp = lattice_params(n, geo)
    sets = {"domain.nx": 22 * n, "collision.lambda": lp["lambda"], "coupling.bounce_back": scheme,
            "run.time": time, "output.mean_last": lp["window"] + lp["window"] % 2, **(extra or {})}
    # No time limit: D/h = 80 takes 10-15 minutes on one core (more on a loaded machine).
    run = runner.run_scene(case.lbde, SCENE, case.work / f"{scheme}{tag}" / f"N{n}", sets,
                           threads=case.threads or 1, load_fields=False, timeout_s=None)
    return run, measure(run, n, lp, geo)


def body(case):
    sc = runner.read_scene(SCENE)
    geo = {"D": 2 * sc["particles"][0]["radius"], "Um": sc["boundary"]["left"]["velocity"][0],
           "nu": sc["fluid"]["nu"], "rho": sc["fluid"]["rho0"], "lx": sc["domain"]["lx"],
           "thickness": sc["coupling"]["thickness"]}
    geo["Umean"] = 2.0 * geo["Um"] / 3.0  # mean of the parabola
    ns = RESOLUTIONS[case.mode] + (EXTENDED if case.mode == "full" and case.extended else [])
    results = {}
    for scheme, label in SCHEMES:
        runs, meas = [], []
        for n in ns:
            run, m = run_one(case, scheme, n, geo)
            runs.append(run)
            meas.append(m)
        results[scheme] = (label, runs, meas)

    variants, thr, conv, work = [], [], [], []
    settle = 0.0
    for scheme, (label, runs, meas) in results.items():
        errors = [m["error"] for m in meas]
        extras = [{k: v for k, v in m.items() if k not in ("error", "t", "cd_t")} for m in meas]
        variants.append({"name": label, "rows": report.make_rows(ns, errors, runs, extras)})
        for n_lim, limit in CD_LIMITS[scheme].items():
            if n_lim in ns:
                thr.append(th.at_most(f"{label}: C_D relative error at D/h = {n_lim}",
                                      errors[ns.index(n_lim)], limit))
        settle = max(settle, max(m["settle"] for m in meas))
        order = analysis.observed_order(ns, errors)
        conv.append({"label": label, "N": ns, "error": errors, "order": order})
        work.append({"label": label, "error": errors, "wall": [r.summary["wall_time_s"] for r in runs]})
    thr.append(th.at_most("every run settled: change of the period-mean C_D over the last period",
                          settle, SETTLE_LIMIT))
    bud = budget.Budget()
    for scheme, (label, runs, meas) in results.items():
        for n, m in zip(ns, meas):
            bud.add(f"{label}: C_D", n, m["C_D"], m["error"], "John & Matthies (2001)", m["iteration_error"])
    thr.append(bud.threshold())
    variants.append(bud.variant(perturbation="– (no round-off runs in this case: not measured)"))

    notes = []
    if case.mode == "gate":
        notes.append("Gate mode runs D/h = 10 and 20 only (D/h = 40 costs about 1.5 minutes per scheme); "
                     "the D/h = 40 thresholds (simple <= 2.5 %, Bouzidi <= 0.5 %) are checked in full mode.")
    else:
        if 80 not in ns:
            notes.append("D/h = 80 (10-15 minutes per scheme) runs with `ci/report --full` (--extended) only.")
        # Two checks of the set-up, reported only: the run time and the outlet pressure level.
        _, long_run = run_one(case, "bouzidi", 10, geo, time=3 * RUN_TIME, tag="_long")
        c10 = results["bouzidi"][2][0]["C_D"]
        notes.append(f"Run-time check (Bouzidi, D/h = 10): C_D = {long_run['C_D']:.6f} after "
                     f"{3 * RUN_TIME:g} s against {c10:.6f} after {RUN_TIME:g} s, a relative change of "
                     f"{abs(long_run['C_D'] / c10 - 1):.2e}.")
        shift = -sc["boundary"]["right"]["pressure"]
        _, p0 = run_one(case, "bouzidi", 20, geo, tag="_p0", extra={
            "boundary.right.pressure": 0.0, "fluid.pressure": sc["fluid"]["pressure"] + shift})
        c20 = results["bouzidi"][2][ns.index(20)]["C_D"]
        notes.append(f"Outlet-pressure check (Bouzidi, D/h = 20): with the outlet at 0 Pa instead of "
                     f"{-shift:g} Pa, C_D = {p0['C_D']:.6f} (error {p0['error']:.3e}) against {c20:.6f} "
                     f"(error {results['bouzidi'][2][ns.index(20)]['error']:.3e}); dp = {p0['dp_Pa']:.6f} Pa "
                     "against the same dp up to the compressibility of the lattice fluid.")
    case.add_figure("convergence.png", figures.convergence_figure(
        conv, xlabel="D / h (lattice nodes across the disk) [-]",
        ylabel="|C_D - C_D,ref| / C_D,ref [-]", guide_order=2.0,
        title="Drag coefficient error against resolution"),
                    "Relative C_D error against D/h (log-log) for "
                 "both disk boundaries, least-squares slopes in the legend, slope -2 guide.")
    case.add_figure("work_precision.png", figures.work_precision_figure(
        work, ylabel="|C_D - C_D,ref| / C_D,ref [-]", title="Work-precision: C_D error against wall time"),
                    "C_D error against the solver's wall time "
                 "(single thread) for each resolution, one line per boundary scheme.")

    fig, ax = figures._new("C_L and pressure-difference errors")
    for k, (scheme, (label, runs, meas)) in enumerate(results.items()):
        ax.loglog(ns, [max(m["C_L_err"], 1e-17) for m in meas], figures.MARKERS[k] + "-", mfc="none",
                  label=f"C_L, {label}")
        ax.loglog(ns, [max(m["dp_err"], 1e-17) for m in meas], figures.MARKERS[k] + "--", mfc="none",
                  label=f"dp, {label}")
    ax.set_xlabel("D / h (lattice nodes across the disk) [-]")
    ax.set_ylabel("relative error [-]")
    ax.legend(fontsize=8)
    case.add_figure("lift_pressure.png", fig,
                    "Relative errors of the lift coefficient C_L "
                 "and of the front-rear pressure difference dp against D/h.")

    fig, ax = figures._new(f"Drag coefficient history at D/h = {ns[-1]}")
    for k, (scheme, (label, runs, meas)) in enumerate(results.items()):
        m = meas[-1]
        ax.plot(m["t"], m["cd_t"], lw=0.8, label=label)
    lp = lattice_params(ns[-1], geo)
    ax.axvspan(RUN_TIME - lp["period"], RUN_TIME, color="0.85", label="averaging window (1 acoustic period)")
    ax.axhline(CD_REF, color="k", ls=":", lw=1, label=f"reference C_D = {CD_REF:.4f}")
    ax.set_ylim(CD_REF * 0.9, CD_REF * 1.15)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("C_D = 2 F_x / (rho U_mean^2 D) [-]")
    ax.legend(fontsize=8)
    case.add_figure("history.png", fig,
                    f"C_D(t) at D/h = {ns[-1]} (two-step averaged force "
                 "of every LB step): the start rings as the quarter-wave acoustic mode between the Zou-He "
                 "sides; the steady value is the mean over the last acoustic period (shaded).")

    params = {"channel": f"{geo['lx']:g} m x {sc['domain']['ly']:g} m", "D": f"{geo['D']:g} m",
              "disk centre": "(0.2, 0.2) m", "Um (peak inflow)": f"{geo['Um']:g} m/s",
              "U_mean = 2 Um / 3": f"{geo['Umean']:g} m/s", "nu": f"{geo['nu']:g} m^2/s",
              "rho": f"{geo['rho']:g} kg/m^3", "Re = U_mean D / nu": geo["Umean"] * geo["D"] / geo["nu"],
              "collision": sc["collision"]["model"], "resolutions D/h": str(ns),
              "lattice peak inflow u = Um dt/h": ", ".join(f"N={n}: {u_lattice(n):g}" for n in ns),
              "lambda": ", ".join(f"N={n}: {lattice_params(n, geo)['lambda']:.4g}" for n in ns),
              "run time T": f"{RUN_TIME:g} s", "outlet gauge pressure": f"{sc['boundary']['right']['pressure']:g} Pa",
              "threads": case.threads or 1}
    notes += [
        "Force: the momentum-exchange sum over the disk's boundary links, F = sum (f_k(t+) + "
        "f_opp(k)(t+1)) e_k (Ladd 1994; Mei et al. 2002), which for simple bounce-back is the paper's "
        "eq. 7; the value in hydro_forces.csv column fx is its average over two LB steps (paper 2.2). "
        "For the Bouzidi scheme the wall distance q of every link is the exact intersection of the link "
        "with the circle; a link with q < 1/2 whose second fluid node x_FB - e_k is not fluid falls "
        "back to simple bounce-back (none here: an isolated convex disk always has it).",
        "Pressure: the lattice pressure p = c_s^2 (rho - rho0) is averaged over one acoustic period "
        "(output.mean_last) and extrapolated to the surface points (0.15, 0.2) and (0.25, 0.2) by a "
        "least-squares quadratic through the fluid nodes within D/4 of the point along x (at least "
        "three) in the two node rows around y = 0.2, then interpolated linearly in y. Next to the disk "
        "the lattice pressure carries a two-node zig-zag of a few percent of dp, so dp depends on this "
        "estimator at the percent level (three nearest nodes instead of D/4 changes dp by up to 4 % at "
        "D/h = 20); it is reported, not thresholded, and is less accurate than the integrated force.",
        "Compressibility: the outlet gauge pressure (-0.07 Pa) puts the lattice density around the disk "
        "at rho0; with the outlet at 0 Pa the drag is higher by about the density excess "
        "0.07 Pa / (rho c_s^2), c_s^2 = (Um / u)^2 / 3: 0.6 % at D/h = 10 (u = 0.05), 0.15 % from D/h = 20 "
        "on (u = 0.025; full mode measures it), because the lattice force scales with the local density. The lift coefficient is a small difference of "
        "large forces (C_L / C_D ~ 0.2 %) and converges irregularly with the staircase of simple "
        "bounce-back.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
