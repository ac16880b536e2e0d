#!/usr/bin/python3
"""Plane Couette flow: steady linear profile and start-up from rest.

Physics
    Fluid between a fixed wall y = 0 and a wall y = H moving with velocity U along x,
    periodic in x (scenes couette_steady.toml, couette_startup.toml: H = 1 mm, nu = 1e-6 m^2/s,
    U = 1 mm/s, Re = 1). Walls are halfway bounce-back, the moving one with the usual
    momentum correction -2 w_q rho (c_q . u_w)/c_s^2.
    (a) Steady: u_x(y) = U y / H.
    (b) Start-up from rest (impulsive wall start at t = 0): separation of variables gives
        u_x(y, t) = U y/H + sum_{n>=1} 2 U (-1)^n / (n pi) sin(n pi y/H) exp(-nu n^2 pi^2 t/H^2).

Reference
    Steady and start-up Couette solutions: e.g. White, Viscous Fluid Flow, 3rd ed. (2006), ch. 3;
    Pozrikidis, Introduction to Theoretical and Computational Fluid Dynamics, 2nd ed. (2011),
    unsteady Couette flow. Halfway bounce-back reproduces a linear profile exactly (its error
    term is proportional to the second derivative of u, Ginzburg & d'Humieres, PRE 68, 066614
    (2003)), for any lambda.

Measured
    Relative L2 error of u_x over all nodes, nodes at y_j = (j + 1/2) h. For (b) the analytic
    series is evaluated at the simulated time summary["time"] (= steps * dt).

Variants and thresholds (named constants below)
    (a) BGK, lambda in STEADY_LAMBDAS = 0.8, 1.1, 2.0: error <= STEADY_LIMIT = 1e-10 at every N;
        every steady run converged.
    (b) BGK, lambda = 1.1, at t nu/H^2 in STARTUP_TIMES = 0.025, 0.05, 0.2 under diffusive
        scaling (lambda fixed, dt ~ h^2): LSQ observed order >= ORDER_MIN = 1.9.
        The times are the suggested 0.02, 0.05, 0.2 with 0.02 moved to 0.025, so that every
        resolution N >= 8 reaches the time in an integer number of steps (5 t nu/H^2 N^2):
        no resolution-dependent rounding of the end time enters the comparison.
    N = ny = 8, 16, 32 (gate) and 64 (full).
    Error budget (harness/budget.py): every error with its discretization error (0 for the exact
    steady profile; the error itself against the start-up series), its estimated iteration error
    (steady: the solver's estimate for the velocity field x max|u| / rms(u_ref); start-up: 0, a run to
    a fixed time) and its round-off floor (the run repeated with U x (1 + 1e-14) and its step count);
    iteration error <= max(1 % of the discretization error, ITERATION_FLOOR_EXACT = 2.5e-11; the
    exact steady errors bound their own iteration error where below the estimate),
    round-off <= 1 % of the discretization error.
"""
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, budget, analysis, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "Plane Couette flow: steady profile and start-up from rest"
SCENE_STEADY = HERE / "couette_steady.toml"
SCENE_STARTUP = HERE / "couette_startup.toml"
RESOLUTIONS = {"gate": [8, 16, 32], "full": [8, 16, 32, 64]}
STEADY_LAMBDAS = (0.8, 1.1, 2.0)
STARTUP_TIMES = (0.025, 0.05, 0.2)  # dimensionless t nu / H^2

# --- thresholds, next to the reference they check ----------------------------------------
STEADY_LIMIT = 1e-10  # linear profile: halfway bounce-back exact, only round-off remains
# Error budget (harness/budget.py): iteration error <= 1 % of the discretization error; the steady
# profile is exact (discretization error 0: the figure is iteration error plus round-off, which
# this case cannot separate without a long-double run): <= a quarter of its round-off limit, so that
# the verdict of STEADY_LIMIT would stand with four times the iteration error. The solver's field
# estimate sits at its own round-off floor there (1e-13 .. 1.5e-10), and the figure keeps falling
# slowly with the run: lambda = 0.8, N = 64: 1.87e-11 at the stop (180000 steps), 1.55e-11 at 240000.
ITERATION_FLOOR_EXACT = 0.25 * STEADY_LIMIT
ORDER_MIN = 1.9       # second order in space under diffusive scaling (dt ~ h^2)

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",))

REFERENCE = {
    "description": "Streamwise velocity u_x at every node against (a) the steady linear Couette "
                   "profile U y/H and (b) the Fourier-series start-up solution at the simulated "
                   "time; relative L2 error over all nodes.",
    "source": "White, Viscous Fluid Flow, 3rd ed. (2006), ch. 3; Pozrikidis, Introduction to "
              "Theoretical and Computational Fluid Dynamics, 2nd ed. (2011), unsteady Couette "
              "flow; Ginzburg & d'Humieres, PRE 68, 066614 (2003) (bounce-back accuracy)",
}
CASE = Case("couette", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def steady_ux(y, u_wall, height):
    return u_wall * y / height  # steady plane Couette, White (2006) ch. 3


def startup_ux(y, t, u_wall, height, nu):
    """Couette start-up Fourier series (separation of variables, e.g. Pozrikidis 2011)."""
    tau = nu * t / height**2
    n_max = int(math.ceil(math.sqrt(45.0 / (math.pi**2 * tau)))) + 10  # exp(-n^2 pi^2 tau) < 1e-19
    n = np.arange(1, n_max + 1)
    yy = np.asarray(y, dtype=float)[..., None]
    terms = (2.0 * u_wall * (-1.0) ** n / (n * math.pi) * np.sin(n * math.pi * yy / height)
             * np.exp(-nu * n**2 * math.pi**2 * t / height**2))  # series, e.g. Pozrikidis (2011)
    return u_wall * np.asarray(y) / height + terms.sum(axis=-1)


def startup_steps(tau, n, lam) -> int:
    """Steps reaching t = tau H^2/nu with dt = (lambda - 1/2)/3 h^2/nu, h = H/n."""
    steps = tau * n * n * 3.0 / (lam - 0.5)
    if abs(steps - round(steps)) > 1e-9 * steps:
        raise ValueError(f"t nu/H^2 = {tau} is not an integer number of steps at N = {n}")
    return int(round(steps))


def body(case):
    sc = runner.read_scene(SCENE_STEADY)
    height, nu = sc["domain"]["ly"], sc["fluid"]["nu"]
    u_wall = sc["boundary"]["top"]["velocity"][0]
    lam_startup = runner.read_scene(SCENE_STARTUP)["collision"]["lambda"]
    ns = RESOLUTIONS[case.mode]
    variants, thr, conv, work = [], [], [], []
    not_converged, keep = 0, {}
    bud, eps = budget.Budget(), budget.ROUNDOFF_PERTURBATION

    def roundoff(scene, sets, run, reference):
        """|error - error of the run with U x (1 + eps) and the same steps| (harness/budget.py)."""
        s, unsets = budget.fixed_step_settings(run, runner.read_scene(scene), {
            **sets, "boundary.top.velocity": [u_wall * (1.0 + eps), 0.0]})
        r2 = runner.run_scene(case.lbde, scene, Path(str(run.out) + "_roundoff"), s, threads=case.threads,
                              unsets=unsets)
        e = analysis.rel_l2(run.fields.ux, reference(run.fields.y, run.summary["time"], u_wall))
        e2 = analysis.rel_l2(r2.fields.ux, reference(r2.fields.y, r2.summary["time"], u_wall * (1.0 + eps)))
        return abs(e2 - e)

    for lam in STEADY_LAMBDAS:
        label = f"steady, BGK lambda = {lam:g}"
        runs = [runner.run_scene(case.lbde, SCENE_STEADY, case.work / f"steady_{lam:g}" / f"N{n}",
                                 {"domain.ny": n, "collision.lambda": lam}, threads=case.threads)
                for n in ns]
        errors = [analysis.rel_l2(r.fields.ux, steady_ux(r.fields.y, u_wall, height)) for r in runs]
        extras = [{"mach": r.lattice.get("mach"), "converged": bool(r.summary.get("converged"))}
                  for r in runs]
        not_converged += sum(not x["converged"] for x in extras)
        variants.append({"name": label, "rows": report.make_rows(ns, errors, runs, extras,
                                                                  with_orders=False)})
        thr.append(th.at_most(f"{label}: max over N of relative L2 error", max(errors),
                              STEADY_LIMIT))
        conv.append({"label": label, "N": ns, "error": errors, "order": None})
        work.append({"label": label, "error": errors, "wall": [r.summary["wall_time_s"] for r in runs]})
        keep[("steady", lam)] = runs
        for n, r, e in zip(ns, runs, errors):
            ref = lambda y, t, u: steady_ux(y, u, height)  # noqa: E731
            bud.add(f"{label}: relative L2 error", n, e, 0.0, "exact: 0 (linear profile)",
                    budget.l2_iteration_error(r, steady_ux(r.fields.y, u_wall, height)),
                    roundoff(SCENE_STEADY, {"domain.ny": n, "collision.lambda": lam}, r, ref),
                    floor=ITERATION_FLOOR_EXACT, exact=True)

    for tau in STARTUP_TIMES:
        label = f"start-up, t nu/H^2 = {tau:g}"
        runs = [runner.run_scene(case.lbde, SCENE_STARTUP, case.work / f"startup_{tau:g}" / f"N{n}",
                                 {"domain.ny": n, "run.steps": startup_steps(tau, n, lam_startup)},
                                 threads=case.threads) for n in ns]
        errors, extras = [], []
        for r in runs:
            t = r.summary["time"]
            errors.append(analysis.rel_l2(r.fields.ux, startup_ux(r.fields.y, t, u_wall, height, nu)))
            extras.append({"t_nu_over_H2": t * nu / height**2, "mach": r.lattice.get("mach")})
        order = analysis.observed_order(ns, errors)
        variants.append({"name": label, "rows": report.make_rows(ns, errors, runs, extras)})
        thr.append(th.at_least(f"{label}: LSQ observed order, N = {ns[0]}..{ns[-1]}", order,
                               ORDER_MIN))
        conv.append({"label": label, "N": ns, "error": errors, "order": order})
        work.append({"label": label, "error": errors, "wall": [r.summary["wall_time_s"] for r in runs]})
        keep[("startup", tau)] = runs
        for n, r, e in zip(ns, runs, errors):
            ref = lambda y, t, u: startup_ux(y, t, u, height, nu)  # noqa: E731
            bud.add(f"{label}: relative L2 error", n, e, e, "analytic (Fourier series)",
                    0.0, roundoff(SCENE_STARTUP, {"domain.ny": n, "run.steps": startup_steps(tau, n, lam_startup)},
                                  r, ref))  # a run to a fixed time: no iteration error
    thr.append(th.equal_to("steady runs that did not reach steady_tol", not_converged, 0))
    thr += [bud.threshold(), bud.roundoff_threshold()]
    variants.append(bud.variant(perturbation=f"{eps:g} (U)"))
    k = 1 if len(ns) > 1 else 0
    y_fine = np.linspace(0.0, height, 201)
    num, ana = [], [{"label": "steady U y/H", "x": y_fine * 1e3,
                     "y": steady_ux(y_fine, u_wall, height) * 1e3}]
    r = keep[("steady", 1.1)][k]
    num.append({"label": f"steady, lambda 1.1, N = {ns[k]}", "x": r.fields.y[:, 0] * 1e3,
                "y": r.fields.ux[:, 0] * 1e3})
    for tau in STARTUP_TIMES:
        r = keep[("startup", tau)][k]
        t = r.summary["time"]
        ana.append({"label": f"series, t nu/H^2 = {t * nu / height**2:.3g}", "x": y_fine * 1e3,
                    "y": startup_ux(y_fine, t, u_wall, height, nu) * 1e3})
        num.append({"label": f"LB, t nu/H^2 = {t * nu / height**2:.3g}, N = {ns[k]}",
                    "x": r.fields.y[:, 0] * 1e3, "y": r.fields.ux[:, 0] * 1e3})
    case.add_figure("profile.png", figures.profile_figure(
        num, ana, "y [mm]", "u_x [mm/s]", "Couette profiles: start-up and steady"),
                    f"Numerical u_x (markers, N = {ns[k]}) against "
                 "the start-up Fourier series at the three times and the steady linear profile "
                 "(lines).")
    case.add_figure("convergence.png", figures.convergence_figure(conv),
                    "Relative L2 error against N = H/h (log-log); "
                 "start-up curves with their least-squares slope under diffusive scaling, steady "
                 "curves at round-off level.")
    case.add_figure("work_precision.png", figures.work_precision_figure(work),
                    "Work-precision: relative L2 error "
                 "against solver wall time, one line per variant.")

    params = {"H (gap)": f"{height:g} m", "L (periodic length)": f"{sc['domain']['lx']:g} m",
              "nu": f"{nu:g} m^2/s", "rho0": f"{sc['fluid']['rho0']:g} kg/m^3",
              "U (top wall)": f"{u_wall:g} m/s", "Re = U H / nu": u_wall * height / nu,
              "resolutions N = ny": str(ns), "steady lambdas": str(list(STEADY_LAMBDAS)),
              "start-up lambda": lam_startup, "start-up times t nu/H^2": str(list(STARTUP_TIMES)),
              "steady_tol": sc["run"]["steady_tol"], "check_every": sc["run"]["check_every"]}
    notes = [
        "(a) Halfway bounce-back with the moving-wall correction is exact for a linear profile at "
        "any lambda, so the steady error is round-off (no pair-wise order is given for it).",
        "(b) Start-up: every resolution runs an integer number of steps to the same physical time "
        "(steps = 5 (t nu/H^2) N^2 for lambda = 1.1), and the series is evaluated at the time the "
        "solver reports. The impulsive start makes the solution singular at (y = H, t = 0); the "
        "observed order is reported as measured.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
