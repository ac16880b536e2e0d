#!/usr/bin/python3
"""Plane Poiseuille flow driven by a body force, halfway bounce-back walls, periodic in x.

Physics
    Incompressible flow between two fixed plates y = 0 and y = H, driven by a uniform body
    force g (per unit mass) along x. The steady solution is the parabola
        u_x(y) = g / (2 nu) * y (H - y),   u_max = g H^2 / (8 nu).
    Scene: poiseuille.toml (H = 1 mm, nu = 1e-6 m^2/s, g = 8e-3 m/s^2, u_max = 1 mm/s, Re = 1).

Reference
    Analytic plane Poiseuille solution, e.g. White, Viscous Fluid Flow (3rd ed., 2006), ch. 3.
    The lattice Boltzmann solution with halfway bounce-back is the same parabola shifted by a
    constant slip proportional to (Lambda - 3/16) h^2, where Lambda = (lambda+ - 1/2)(lambda- - 1/2)
    is the TRT "magic" combination (BGK: lambda+ = lambda- = lambda). At Lambda = 3/16 the wall
    sits exactly at the half-way link and the parabola is reproduced to round-off
    (Ginzburg & d'Humieres, Phys. Rev. E 68, 066614 (2003); Ginzburg, Verhaeghe & d'Humieres,
    Commun. Comput. Phys. 3, 427 (2008); for BGK: He, Zou, Luo & Dembo, J. Stat. Phys. 87, 115 (1997)).

Measured
    Relative L2 error of u_x over all nodes against the analytic parabola at the node positions
    y_j = (j + 1/2) h, for N = ny = 8, 16, 32 (gate) and 64 (full), at steady state.

Variants and thresholds (named constants below)
    (a) BGK, lambda = 1.1           : LSQ observed order in ORDER_RANGE = [1.9, 2.1]
    (b) TRT, Lambda = 3/16, lambda=1.1: error <= EXACT_LIMIT = 1e-10 at every N
    (c) BGK, lambda = 1/2 + sqrt(3/16): error <= EXACT_LIMIT = 1e-10 at every N
    every steady run converged (steady_tol reached before max_steps).
    Error budget (harness/budget.py): every run's error with its discretization error (analytic;
    0 for the exact variants), its estimated iteration error (the solver's estimate for the velocity
    field x max|u| / rms(u_ref)) and its round-off floor (the run repeated with g x (1 + 1e-14) and
    its step count); iteration error <= max(1 % of the discretization error, ITERATION_FLOOR_EXACT
    = 2.5e-11) for every run (exact variants: the error itself, plus its round-off, bounds the iteration
    error where it is below the estimate), round-off <= 1 % of the discretization error.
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

TITLE = "Plane Poiseuille flow, body-force driven, halfway bounce-back"
SCENE = HERE / "poiseuille.toml"
RESOLUTIONS = {"gate": [8, 16, 32], "full": [8, 16, 32, 64]}

# --- thresholds, next to the reference they check ----------------------------------------
ORDER_RANGE = (1.9, 2.1)   # second-order bounce-back: u_num - u_exact = const * h^2
EXACT_LIMIT = 1e-10        # Lambda = 3/16: exact parabola, only round-off and steady_tol remain
# Error budget (harness/budget.py): iteration error <= 1 % of the discretization error; for the
# exact variants (discretization error 0: the figure is iteration error plus round-off, which this
# case cannot separate without a long-double run) <= a quarter of their round-off limit, so that the
# verdict of EXACT_LIMIT would stand with four times the iteration error: the solver's field estimate
# sits at its own round-off floor there (up to 5.3e-11 of max|u| at N = 64), as in couette/case.py.
ITERATION_FLOOR_EXACT = 0.25 * EXACT_LIMIT

LAMBDA_MAGIC_BGK = 0.5 + math.sqrt(3.0 / 16.0)  # BGK Lambda = (lambda - 1/2)^2 = 3/16
VARIANTS = [  # (key, label, --set overrides, threshold kind)
    ("bgk_1.1", "BGK, lambda = 1.1", {"collision.model": "bgk", "collision.lambda": 1.1}, "order"),
    ("trt_magic", "TRT, Lambda = 3/16, lambda = 1.1",
     {"collision.model": "trt", "collision.lambda": 1.1, "collision.magic": 3.0 / 16.0}, "exact"),
    ("bgk_magic", "BGK, lambda = 1/2 + sqrt(3/16)",
     {"collision.model": "bgk", "collision.lambda": LAMBDA_MAGIC_BGK}, "exact"),
]

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",))

REFERENCE = {
    "description": "Steady streamwise velocity u_x at every lattice node against the analytic "
                   "plane Poiseuille parabola u_x(y) = g/(2 nu) y (H - y) evaluated at the node "
                   "positions y_j = (j + 1/2) h; relative L2 error over all nodes.",
    "source": "White, Viscous Fluid Flow, 3rd ed. (2006), ch. 3 (plane Poiseuille flow); "
              "Ginzburg & d'Humieres, PRE 68, 066614 (2003); Ginzburg, Verhaeghe & d'Humieres, "
              "Commun. Comput. Phys. 3, 427 (2008)",
}
CASE = Case("poiseuille", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def analytic_ux(y, g, nu, height):
    return g / (2.0 * nu) * y * (height - y)  # analytic plane Poiseuille, White (2006) ch. 3


def measure(run, g, nu, height) -> dict:
    f = run.fields
    u_ref = analytic_ux(f.y, g, nu, height)
    h = run.lattice["h"]
    lo, hi = analysis.parabola_roots(f.y[:, 0], f.ux.mean(axis=1))  # apparent wall positions
    return {"error": analysis.rel_l2(f.ux, u_ref),
            "wall_offset_h": max(-lo, hi - height) / h,  # > 0: apparent wall outside the channel
            "mach": run.lattice.get("mach"), "converged": bool(run.summary.get("converged")),
            "iteration_error": budget.l2_iteration_error(run, u_ref) if run.summary.get("steady_check") else None}


def body(case):
    scene = runner.read_scene(SCENE)
    height, nu = scene["domain"]["ly"], scene["fluid"]["nu"]
    g = scene["force"]["acceleration"][0]
    u_max = g * height**2 / (8.0 * nu)  # centre-line velocity of the parabola
    ns = RESOLUTIONS[case.mode]
    results, fields_at, bud = {}, {}, budget.Budget()
    eps = budget.ROUNDOFF_PERTURBATION
    for key, label, sets, kind in VARIANTS:
        runs, meas = [], []
        for n in ns:
            run = runner.run_scene(case.lbde, SCENE, case.work / key / f"N{n}",
                                   {**sets, "domain.ny": n}, threads=case.threads)
            runs.append(run)
            meas.append(measure(run, g, nu, height))
            fields_at[(key, n)] = run.fields
            # round-off: the same run with g x (1 + eps) and its step count (harness/budget.py)
            s, unsets = budget.fixed_step_settings(run, scene, {**sets, "domain.ny": n,
                                                               "force.acceleration": [g * (1.0 + eps), 0.0]})
            ro = runner.run_scene(case.lbde, SCENE, case.work / key / f"N{n}_roundoff", s,
                                  threads=case.threads, unsets=unsets)
            m2 = measure(ro, g * (1.0 + eps), nu, height)
            e = meas[-1]["error"]
            exact = kind == "exact"
            bud.add(f"{label}: relative L2 error", n, e, 0.0 if exact else e,
                    "exact: 0 (Lambda = 3/16)" if exact else "analytic (plane Poiseuille)",
                    meas[-1]["iteration_error"], abs(m2["error"] - e),
                    floor=ITERATION_FLOOR_EXACT if exact else 0.0, exact=exact)
        results[key] = (label, kind, runs, meas)

    variants, thr, conv_series, work_series = [], [], [], []
    not_converged = 0
    for key, (label, kind, runs, meas) in results.items():
        errors = [m["error"] for m in meas]
        extras = [{k: v for k, v in m.items() if k != "error"} for m in meas]
        variants.append({"name": label, "rows": report.make_rows(ns, errors, runs, extras,
                                                                  with_orders=kind == "order")})
        not_converged += sum(not m["converged"] for m in meas)
        order = analysis.observed_order(ns, errors)
        if kind == "order":
            thr.append(th.within(f"{label}: LSQ observed order, N = {ns[0]}..{ns[-1]}",
                                 order, *ORDER_RANGE))
        else:
            thr.append(th.at_most(f"{label}: max over N of relative L2 error", max(errors),
                                  EXACT_LIMIT))
        conv_series.append({"label": label, "N": ns, "error": errors,
                            "order": order if kind == "order" else None})
        work_series.append({"label": label, "error": errors,
                            "wall": [r.summary["wall_time_s"] for r in runs]})
    thr.append(th.equal_to("steady runs that did not reach steady_tol", not_converged, 0))
    thr += [bud.threshold(), bud.roundoff_threshold()]
    variants.append(bud.variant(perturbation=f"{eps:g} (g)"))
    n0 = ns[0]
    y_fine = np.linspace(0.0, height, 201)
    num = [{"label": f"{label}, N = {n0}", "x": fields_at[(key, n0)].y[:, 0] * 1e3,
            "y": fields_at[(key, n0)].ux[:, 0] * 1e3} for key, (label, *_) in results.items()]
    case.add_figure("profile.png", figures.profile_figure(
        num, [{"label": "analytic g/(2 nu) y (H - y)", "x": y_fine * 1e3,
               "y": analytic_ux(y_fine, g, nu, height) * 1e3}],
        "y [mm]", "u_x [mm/s]", f"Poiseuille profile at N = {n0}"),
                    f"Numerical u_x (first column, markers) at "
                 f"N = {n0} for the three variants against the analytic parabola (line).")
    n1 = ns[1]
    res = []
    for key, (label, *_) in results.items():
        f = fields_at[(key, n1)]
        res.append({"label": label, "x": f.y[:, 0] / height,
                    "y": (f.ux[:, 0] - analytic_ux(f.y[:, 0], g, nu, height)) / u_max})
    case.add_figure("residual.png", figures.residual_figure(
        res, "y / H [-]", "|u_x - u_analytic| / u_max [-]", f"Profile residual at N = {n1}"),
                    f"Residual across the channel at N = {n1}: "
                 "BGK lambda = 1.1 carries a uniform O(h^2) slip; both Lambda = 3/16 variants "
                 "are at round-off level, i.e. the wall is exactly at the half-way link.")
    case.add_figure("convergence.png", figures.convergence_figure(conv_series),
                    "Relative L2 error of u_x against N = H/h "
                 "(log-log) with the least-squares slope for BGK lambda = 1.1; the Lambda = 3/16 "
                 "variants stay at round-off.")
    case.add_figure("work_precision.png", figures.work_precision_figure(work_series),
                    "Work-precision: relative L2 error "
                 "against solver wall time to steady state, one line per variant.")

    params = {"H (channel height)": f"{height:g} m", "L (periodic length)":
              f"{scene['domain']['lx']:g} m", "nu": f"{nu:g} m^2/s",
              "rho0": f"{scene['fluid']['rho0']:g} kg/m^3", "g (body force)": f"{g:g} m/s^2",
              "u_max = g H^2/(8 nu)": f"{u_max:g} m/s", "Re = u_max H / nu": u_max * height / nu,
              "resolutions N = ny": str(ns), "steady_tol": scene["run"]["steady_tol"],
              "check_every": scene["run"]["check_every"],
              "lambda (c) = 1/2 + sqrt(3/16)": LAMBDA_MAGIC_BGK}
    notes = [
        "Variants (b) and (c) both have Lambda = (lambda+ - 1/2)(lambda- - 1/2) = 3/16: TRT with "
        "magic parameter 3/16, and BGK with lambda = 1/2 + sqrt(3/16) (lambda+ = lambda-). For this "
        "combination the halfway bounce-back places the wall exactly at the half-way link, so the "
        "parabola is reproduced to round-off at every resolution (Ginzburg & d'Humieres 2003; "
        "Ginzburg, Verhaeghe & d'Humieres 2008). The residual figure and the column "
        "`wall_offset_h` show it: the roots of a least-squares parabola through the numerical "
        "profile (the apparent walls) lie at y = 0 and y = H to round-off for (b) and (c), but "
        "outside the channel by an O(h^2) distance for BGK lambda = 1.1. No pair-wise order is given "
        "for (b) and (c): their errors are round-off, not discretisation error.",
        "Steady state: the solver stops when max|m(t) - m(t - check_every)| / max|m| < steady_tol, "
        "m(t) = (u(t) + 2 u(t-1) + u(t-2))/4; "
        "check_every is longer than two decay times H^2/(pi^2 nu) of the slowest mode, so the "
        "transient left at the stop is about steady_tol (1e-12), far below the 1e-10 limit; a "
        "tighter steady_tol is not reachable (round-off floor about 4e-13 at N = 64).",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
