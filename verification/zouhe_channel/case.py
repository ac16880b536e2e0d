#!/usr/bin/python3
"""Pressure- and velocity-driven channel with Zou-He open boundaries (the paper's set-up, no grains).

Physics
    Channel of height H = ly, length lx = 3 H, halfway bounce-back walls on y = 0 and y = H,
    BGK lambda = 1.1 (the paper's). Zou-He (1997) boundaries impose their value at the first
    and last node columns, x = h/2 and x = lx - h/2, a distance Leff = (nx - 1) h apart.
    (a) zouhe_pressure.toml: p = dP on the left column, p = 0 on the right column. Steady,
        fully developed incompressible solution
            u_x(y) = (dP / Leff) / (2 rho0 nu) * y (H - y),   u_y = 0,   p linear in x.
        dP = 5e-4 Pa keeps the density variation dP/(rho0 c_s^2) below 1e-3 (9.4e-4 at N = 8,
        falling as 1/N^2 under diffusive scaling), so compressibility errors stay small.
    (b) zouhe_velocity.toml: parabolic velocity inlet u_x = 4 U s (H - s)/H^2 (peak U = 2e-5 m/s)
        on the left column, p = 0 on the right column. The inlet nodes must carry the imposed
        values; downstream the flow is the same parabola 4 U y (H - y)/H^2.

Reference
    Plane Poiseuille solution (White, Viscous Fluid Flow, 3rd ed. 2006, ch. 3); Zou & He,
    Phys. Fluids 9, 1591 (1997) for the boundary scheme.

Measured
    (a) Relative L2 error of u_x at x = lx/2 (mean of the two central columns, i.e. linear
        interpolation to lx/2; nx is even) against the analytic profile at y_j = (j + 1/2) h.
        Also: the largest such error over all columns; the column mass flux
        F_i = sum_j rho u_x (max |F_i - mean F| / mean F over every column, boundary columns
        included); the centre-line pressure (mean of the two central rows) against its
        least-squares line, max deviation / dP.
    (b) Inlet column: max |u_x - 4 U y_j (H - y_j)/H^2| / U and max |u_y| / U. Downstream:
        relative L2 error at x = lx/2 and at the outlet-adjacent column i = nx - 2.

Thresholds (named constants below); N = ny = 8, 16, 32 (gate) and 64 (full)
    (a) LSQ observed order >= ORDER_MIN = 1.8; error at N = 32 <= ERROR_LIMIT_N32 = 1 %;
        column flux deviation <= FLUX_LIMIT = 1e-8 at every N; centre-line pressure deviation
        from linear <= PRESSURE_LINEARITY_LIMIT = 1e-3 dP at every N (compressibility bends p(x)
        by about (dP/(rho0 c_s^2))/8 < 1.2e-4 dP here; 1e-3 is the density-variation budget).
    (b) inlet u_x and u_y errors <= INLET_LIMIT = 1e-12 at every N; downstream errors at lx/2
        and at the outlet-adjacent column <= ERROR_LIMIT_N32 = 1 % at N = 32 (the limit of (a)).
    every steady run converged.
    Error budget (harness/budget.py; ASME V&V 20, Roy & Oberkampf 2010): for every L2 error, inlet
    error and column-flux deviation at every N, the discretization error (against the analytic
    profile; 0 for the flux, which the exact steady scheme keeps constant, and for the imposed inlet
    values), the estimated iteration error and the round-off floor side by side; iteration error
    <= max(1 % of the discretization error, FLUX_ITERATION_FLOOR = 1e-10 for the flux,
    1e-14 for the inlet) for every figure, and the round-off floor within the same allowance.
    Every steady run is also carried on to twice its steps (budget.carried_settings): each figure's
    change over the extra steps (its iteration error, measured) is within the same allowance, and
    the solver's estimate is at least 0.1 of that change where it is above round-off.

Steady state
    Both scenes stop on the column mass flux (run.steady_quantity = "column_flux",
    steady_tol = 3e-11): the solver extrapolates the remaining change of F_i from the geometric rate of
    its changes between checks and adds the period-2 mode the final fields keep (SCENE_KEYS.md). The
    estimated iteration error of a flux deviation is twice that (F_i and the mean each move by it); of
    an L2 error of u_x, the velocity field's estimate x max|u| / rms(u_ref) (summary.json
    steady_check.iteration_error_fields); of the imposed inlet values 0.
"""
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, analysis, budget, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "Channel with Zou-He pressure and velocity boundaries"
SCENE_P = HERE / "zouhe_pressure.toml"
SCENE_V = HERE / "zouhe_velocity.toml"
RESOLUTIONS = {"gate": [8, 16, 32], "full": [8, 16, 32, 64]}

# --- thresholds, next to the reference they check ----------------------------------------
ORDER_MIN = 1.8                  # second-order bulk + bounce-back, diffusive scaling
ERROR_LIMIT_N32 = 0.01           # relative L2 error at 32 cells across
N_ERROR_CHECK = 32
FLUX_LIMIT = 1e-8                # steady mass conservation column to column
PRESSURE_LINEARITY_LIMIT = 1e-3  # max |p - linear fit| / dP along the centre line
INLET_LIMIT = 1e-12              # Zou-He velocity inlet imposes the node values exactly
# Error budget (harness/budget.py): iteration error <= 1 % of the discretization error; the column
# flux is constant in the exact steady LB solution (the scheme conserves mass node by node), so its
# discretization error is zero and its iteration error gets 1 % of its limit, near round-off.
FLUX_ITERATION_FLOOR = 0.01 * FLUX_LIMIT
# Round-off runs: the driving perturbed by a relative eps, the same step count. The velocity inlet's
# U (lattice ~1e-4) takes harness/budget.py's 1e-14; dP moves the lattice density 1 + O(1e-7) only,
# so its perturbation must be ~1e-9 to reach the density's last bit (1e-9 x 1e-7 = 1e-16).
EPS_DP = 2.0**-30

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",))

REFERENCE = {
    "description": "Steady u_x against the incompressible plane Poiseuille profile: (a) pressure "
                   "drop dP over Leff = (nx - 1) h, u = (dP/Leff)/(2 rho0 nu) y (H - y), at "
                   "x = lx/2; (b) parabolic Zou-He velocity inlet 4 U y (H - y)/H^2 at the inlet "
                   "column and downstream. Plus column mass-flux constancy and linearity of the "
                   "centre-line pressure.",
    "source": "White, Viscous Fluid Flow, 3rd ed. (2006), ch. 3 (plane Poiseuille flow); "
              "Zou & He, Phys. Fluids 9, 1591 (1997) (pressure and velocity boundaries)",
}
CASE = Case("zouhe_channel", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def poiseuille_dp(y, dp, leff, rho0, nu, height):
    return dp / leff / (2.0 * rho0 * nu) * y * (height - y)  # plane Poiseuille, White (2006) ch. 3


def parabola(y, u_peak, height):
    return 4.0 * u_peak * y * (height - y) / height**2  # imposed/fully developed parabola, peak U


def mid_column(a):
    """Value at x = lx/2: the central column (odd nx) or the mean of the two central ones."""
    nx = a.shape[1]
    return a[:, nx // 2] if nx % 2 else 0.5 * (a[:, nx // 2 - 1] + a[:, nx // 2])


def centre_line(a):
    """Value at y = H/2: the central row (odd ny) or the mean of the two central ones."""
    ny = a.shape[0]
    return a[ny // 2] if ny % 2 else 0.5 * (a[ny // 2 - 1] + a[ny // 2])


def flux_deviation(f):
    flux = (f.rho * f.ux).sum(axis=0)  # column mass flux per unit h: sum_j rho u_x
    return float(np.max(np.abs(flux - flux.mean())) / flux.mean()), flux


def two_step_mean(run):
    """The fields averaged over the two steps after the stop (fields_mean.csv, output.mean_last = 2)."""
    return runner.Fields.from_csv(run.out / "fields_mean.csv", run.lattice["nx"], run.lattice["ny"])


def iteration_errors(run, u_ref):
    """Estimated iteration errors of the figures of a run (summary.json steady_check, the solver's
    geometric extrapolation, sim/steady_monitor.hpp): a relative L2 error of u_x changes by at most
    max|du| / rms(u_ref), i.e. the velocity field's estimate x max|u| / rms(u_ref); a flux deviation
    max|F_i - mean F| / mean F by at most twice the flux's (each F_i and the mean move by it); over
    the two-step mean the period-2 part cancels, which leaves twice the remaining change."""
    s = run.summary
    if not s.get("steady_check"):  # a fixed-step run (the round-off runs): no estimate
        return {}
    u_max = float(np.max(np.hypot(run.fields.ux, run.fields.uy)))
    it_u = budget.steady_iteration_error(s, "iteration_error_fields") * u_max / float(np.sqrt(np.mean(u_ref**2)))
    q = s["steady_check"]["iteration_error"]
    flux = 2.0 * budget.steady_iteration_error(s) if q["quantity"] == "column_flux" else float("inf")
    mean2 = 2.0 * q["remaining"] if q["quantity"] == "column_flux" and q["remaining"] is not None else float("inf")
    return {"iteration_error_u": it_u, "iteration_error_flux": flux, "iteration_error_flux_mean2": mean2}


def measure_pressure(run, dp, rho0, nu, height):
    f, h, nx = run.fields, run.lattice["h"], run.lattice["nx"]
    leff = (nx - 1) * h
    u_ref = poiseuille_dp(f.y[:, 0], dp, leff, rho0, nu, height)
    p_c = centre_line(f.p)
    return {"error": analysis.rel_l2(mid_column(f.ux), u_ref),
            "err_max_over_columns": max(analysis.rel_l2(f.ux[:, i], u_ref) for i in range(nx)),
            "flux_dev": flux_deviation(f)[0],
            "p_linear_dev": analysis.max_deviation_from_line(f.x[0], p_c) / dp,
            "drho_over_rho0": float((f.rho.max() - f.rho.min()) / rho0),
            "mach": run.lattice.get("mach"), "converged": bool(run.summary.get("converged")),
            **iteration_errors(run, u_ref)}


def measure_velocity(run, u_peak, height):
    f, nx = run.fields, run.lattice["nx"]
    y = f.y[:, 0]
    u_ref = parabola(y, u_peak, height)
    return {"error": analysis.rel_l2(mid_column(f.ux), u_ref),
            "err_outlet_adjacent": analysis.rel_l2(f.ux[:, nx - 2], u_ref),
            "inlet_ux_err": analysis.max_abs_rel(f.ux[:, 0], u_ref, u_peak),
            "inlet_uy_err": analysis.max_abs_rel(f.uy[:, 0], 0.0 * y, u_peak),
            "flux_dev": flux_deviation(f)[0],
            # the same over the two-step mean after the stop (output.mean_last = 2): the period-2 mode,
            # which the impulsive inlet start excites and the final fields keep, averages out
            "flux_dev_mean2": flux_deviation(two_step_mean(run))[0],
            "period2_amplitude": (run.summary.get("steady_check") or {}).get("period2_amplitude"),
            "mach": run.lattice.get("mach"), "converged": bool(run.summary.get("converged")),
            **iteration_errors(run, u_ref)}


def initial_pressure(dp, nx, h):
    """Linear drop from dP at x = h/2 to 0 at x = lx - h/2: (p at the origin, gradient)."""
    leff = (nx - 1) * h
    return dp * (1.0 + 0.5 * h / leff), [-dp / leff, 0.0]


def body(case):
    sp, sv = runner.read_scene(SCENE_P), runner.read_scene(SCENE_V)
    height, lx, nu, rho0 = sp["domain"]["ly"], sp["domain"]["lx"], sp["fluid"]["nu"], sp["fluid"]["rho0"]
    dp = sp["boundary"]["left"]["pressure"] - sp["boundary"]["right"]["pressure"]
    u_peak = sv["boundary"]["left"]["velocity"][0]
    ns = RESOLUTIONS[case.mode]
    runs_p, runs_v, m_p, m_v, ro_p, ro_v, it_p, it_v = [], [], [], [], [], [], [], []
    eps = budget.ROUNDOFF_PERTURBATION
    p_left, p_right = sp["boundary"]["left"]["pressure"], sp["boundary"]["right"]["pressure"]

    def roundoff(m, m2):
        return {k: abs(m2[k] - m[k]) for k in m if isinstance(m[k], float) and isinstance(m2.get(k), float)}

    for n in ns:
        h = height / n
        settings = {"domain.ny": n}
        # each run, then (round-off) the same run with its driving input perturbed by eps and the same
        # step count, and (carried) the same run for budget.CARRY_FACTOR x its steps: the figures'
        # change over the extra steps is their iteration error, measured
        for dp_n, tag in ((dp, ""), (dp * (1.0 + EPS_DP), "_roundoff"), (dp, "_carried")):
            p0, grad = initial_pressure(dp_n, int(round(lx / h)), h)
            s = {**settings, "fluid.pressure": p0, "fluid.pressure_gradient": grad,
                 "boundary.left.pressure": p_right + dp_n}
            unsets = ()
            if tag:
                s, unsets = (budget.fixed_step_settings if tag == "_roundoff" else budget.carried_settings)(
                    runs_p[-1], sp, s)
            r = runner.run_scene(case.lbde, SCENE_P, case.work / "pressure" / f"N{n}{tag}", s,
                                 threads=case.threads, unsets=unsets)
            m = measure_pressure(r, dp_n, rho0, nu, height)
            if tag:
                (ro_p if tag == "_roundoff" else it_p).append(roundoff(m_p[-1], m))
            else:
                runs_p.append(r)
                m_p.append(m)
        for u_n, tag in ((u_peak, ""), (u_peak * (1.0 + eps), "_roundoff"), (u_peak, "_carried")):
            s, unsets = {**settings, "boundary.left.velocity": [u_n, 0.0]}, ()
            if tag:
                s, unsets = (budget.fixed_step_settings if tag == "_roundoff" else budget.carried_settings)(
                    runs_v[-1], sv, s)
            r = runner.run_scene(case.lbde, SCENE_V, case.work / "velocity" / f"N{n}{tag}", s,
                                 threads=case.threads, unsets=unsets)
            m = measure_velocity(r, u_n, height)
            if tag:
                (ro_v if tag == "_roundoff" else it_v).append(roundoff(m_v[-1], m))
            else:
                runs_v.append(r)
                m_v.append(m)

    def rows(meas, runs):
        return report.make_rows(ns, [m["error"] for m in meas], runs,
                                [{k: v for k, v in m.items() if k != "error"} for m in meas])

    lab_p, lab_v = "(a) pressure inlet/outlet, error at x = lx/2", "(b) parabolic velocity inlet, error at x = lx/2"
    variants = [{"name": lab_p, "rows": rows(m_p, runs_p)}, {"name": lab_v, "rows": rows(m_v, runs_v)}]
    err_p = [m["error"] for m in m_p]
    err_v = [m["error"] for m in m_v]
    order_p, order_v = analysis.observed_order(ns, err_p), analysis.observed_order(ns, err_v)
    k32 = ns.index(N_ERROR_CHECK)
    thr = [
        th.at_least(f"(a) LSQ observed order of the error at lx/2, N = {ns[0]}..{ns[-1]}", order_p, ORDER_MIN),
        th.at_most(f"(a) relative L2 error at lx/2, N = {N_ERROR_CHECK}", err_p[k32], ERROR_LIMIT_N32),
        th.at_most("(a) column mass-flux deviation max|F_i - mean|/mean, max over N",
                   max(m["flux_dev"] for m in m_p), FLUX_LIMIT),
        th.at_most("(a) centre-line pressure deviation from its linear fit / dP, max over N",
                   max(m["p_linear_dev"] for m in m_p), PRESSURE_LINEARITY_LIMIT),
        th.at_most("(b) inlet column max|u_x - imposed| / U, max over N",
                   max(m["inlet_ux_err"] for m in m_v), INLET_LIMIT),
        th.at_most("(b) inlet column max|u_y| / U, max over N",
                   max(m["inlet_uy_err"] for m in m_v), INLET_LIMIT),
        th.at_most(f"(b) relative L2 error at lx/2, N = {N_ERROR_CHECK}", err_v[k32], ERROR_LIMIT_N32),
        th.at_most(f"(b) relative L2 error at the outlet-adjacent column, N = {N_ERROR_CHECK}",
                   m_v[k32]["err_outlet_adjacent"], ERROR_LIMIT_N32),
        th.equal_to("steady runs that did not reach steady_tol",
                    sum(not m["converged"] for m in m_p + m_v), 0),
    ]
    bud = budget.Budget()
    exact = "exact: 0 (the steady scheme conserves mass node by node)"
    for n, m, ro, it in zip(ns, m_p, ro_p, it_p):
        bud.add("(a) relative L2 error of u_x at lx/2", n, m["error"], m["error"], "analytic (plane Poiseuille)",
                m["iteration_error_u"], ro.get("error"), measured=it.get("error"))
        bud.add("(a) column mass-flux deviation", n, m["flux_dev"], 0.0, exact, m["iteration_error_flux"],
                ro.get("flux_dev"), floor=FLUX_ITERATION_FLOOR, measured=it.get("flux_dev"))
    for n, m, ro, it in zip(ns, m_v, ro_v, it_v):
        bud.add("(b) relative L2 error of u_x at lx/2", n, m["error"], m["error"], "analytic (parabola)",
                m["iteration_error_u"], ro.get("error"), measured=it.get("error"))
        bud.add("(b) relative L2 error at the outlet-adjacent column", n, m["err_outlet_adjacent"],
                m["err_outlet_adjacent"], "analytic (parabola)", m["iteration_error_u"], ro.get("err_outlet_adjacent"),
                measured=it.get("err_outlet_adjacent"))
        bud.add("(b) inlet column max|u_x - imposed| / U", n, m["inlet_ux_err"], 0.0,
                "exact: 0 (imposed at every step)", 0.0, ro.get("inlet_ux_err"), floor=0.01 * INLET_LIMIT)
        bud.add("(b) column mass-flux deviation, final fields", n, m["flux_dev"], 0.0, exact,
                m["iteration_error_flux"], ro.get("flux_dev"), floor=FLUX_ITERATION_FLOOR, measured=it.get("flux_dev"))
        bud.add("(b) column mass-flux deviation, two-step mean", n, m["flux_dev_mean2"], 0.0, exact,
                m["iteration_error_flux_mean2"], ro.get("flux_dev_mean2"), floor=FLUX_ITERATION_FLOOR,
                measured=it.get("flux_dev_mean2"))
    thr += [bud.threshold(), bud.roundoff_threshold(), bud.measured_threshold(), bud.estimate_threshold()]
    variants.append(bud.variant(perturbation=f"{EPS_DP:.3g} (dP, variant a), {eps:g} (U, variant b)"))
    k = 1 if len(ns) > 1 else 0
    rp, rv = runs_p[k], runs_v[k]
    y_fine = np.linspace(0.0, height, 201)
    leff = (rp.lattice["nx"] - 1) * rp.lattice["h"]
    nx_v = rv.lattice["nx"]
    case.add_figure("profile.png", figures.profile_figure(
        [{"label": f"(a) x = lx/2, N = {ns[k]}", "x": rp.fields.y[:, 0] * 1e3,
          "y": mid_column(rp.fields.ux) * 1e6},
         {"label": f"(b) inlet column, N = {ns[k]}", "x": rv.fields.y[:, 0] * 1e3, "y": rv.fields.ux[:, 0] * 1e6},
         {"label": f"(b) x = lx/2, N = {ns[k]}", "x": rv.fields.y[:, 0] * 1e3, "y": mid_column(rv.fields.ux) * 1e6},
         {"label": f"(b) outlet-adjacent column, N = {ns[k]}", "x": rv.fields.y[:, 0] * 1e3,
          "y": rv.fields.ux[:, nx_v - 2] * 1e6}],
        [{"label": "(a) (dP/Leff)/(2 rho0 nu) y (H - y)", "x": y_fine * 1e3,
          "y": poiseuille_dp(y_fine, dp, leff, rho0, nu, height) * 1e6},
         {"label": "(b) 4 U y (H - y)/H^2", "x": y_fine * 1e3, "y": parabola(y_fine, u_peak, height) * 1e6}],
        "y [mm]", "u_x [um/s]", "Channel profiles"),
                    f"u_x across the channel at N = {ns[k]} (markers) "
                 "against the analytic parabolas (lines): pressure-driven at x = lx/2, and the "
                 "velocity-inlet variant at the inlet column, at lx/2 and next to the outlet.")
    pdev = []
    for n, r in zip(ns, runs_p):
        x, p_c = r.fields.x[0], centre_line(r.fields.p)
        a, b = analysis.linear_fit(x, p_c)
        pdev.append({"label": f"(a) N = {n}", "x": x / lx, "y": (p_c - (a * x + b)) / dp})
    case.add_figure("pressure.png", figures.residual_figure(
        pdev, "x / lx [-]", "|p_centre - linear fit| / dP [-]",
        "Centre-line pressure: deviation from linear, pressure-driven channel"),
                    "Deviation of the centre-line gauge pressure from "
                 "its least-squares line, relative to dP, at every resolution (limit "
                 f"{PRESSURE_LINEARITY_LIMIT:g}); the largest values sit next to the Zou-He columns.")
    fl = []
    for lab, r in (("(a)", rp), ("(b)", rv)):
        _, flux = flux_deviation(r.fields)
        fl.append({"label": f"{lab} N = {ns[k]}", "x": r.fields.x[0] / lx, "y": flux / flux.mean() - 1.0})
    _, flux = flux_deviation(two_step_mean(rv))
    fl.append({"label": f"(b) N = {ns[k]}, two-step mean after the stop", "x": rv.fields.x[0] / lx,
               "y": flux / flux.mean() - 1.0})
    case.add_figure("flux.png", figures.residual_figure(
        fl, "x / lx [-]", "|F_i / mean(F) - 1| [-]", "Column mass flux F_i = sum_j rho u_x"),
                    f"Deviation of the column mass flux from its mean, "
                 f"every column including the Zou-He ones, N = {ns[k]} (limit {FLUX_LIMIT:g} for (a)); for (b) "
                 "also over the two-step mean after the stop, where the period-2 mode cancels.")
    case.add_figure("convergence.png", figures.convergence_figure(
        [{"label": "(a) pressure-driven, x = lx/2", "N": ns, "error": err_p, "order": order_p},
         {"label": "(b) velocity inlet, x = lx/2", "N": ns, "error": err_v, "order": order_v}]),
                    "Relative L2 error of u_x at x = lx/2 against "
                 "N = H/h (log-log, diffusive scaling) with least-squares slopes.")
    case.add_figure("work_precision.png", figures.work_precision_figure(
        [{"label": lab_p, "error": err_p, "wall": [r.summary["wall_time_s"] for r in runs_p]},
         {"label": lab_v, "error": err_v, "wall": [r.summary["wall_time_s"] for r in runs_v]}]),
                    "Work-precision: error at x = lx/2 against "
                 "solver wall time to steady state.")

    params = {"H (height)": f"{height:g} m", "lx (length)": f"{lx:g} m", "nu": f"{nu:g} m^2/s",
              "rho0": f"{rho0:g} kg/m^3", "collision": f"BGK, lambda = {sp['collision']['lambda']:g}",
              "dP (variant a)": f"{dp:g} Pa", "U peak inlet (variant b)": f"{u_peak:g} m/s",
              "resolutions N = ny": str(ns), "steady_tol": sp["run"]["steady_tol"],
              "check_every": sp["run"]["check_every"]}
    notes = [
        "Comparison location: x = lx/2, obtained as the mean of the two central columns (nx = 3N "
        "is even). `err_max_over_columns` gives the largest column error over the whole channel, "
        "Zou-He columns included. Leff = (nx - 1) h is the distance between the two Zou-He "
        "columns, where the pressures are imposed.",
        "The pressure-driven runs start from the linear pressure drop between the Zou-He columns "
        "(fluid.pressure and fluid.pressure_gradient). Starting from p = 0 instead excites the "
        "undamped period-2 staggered lattice mode: the steady-state check compares fields filtered "
        "by (u(t) + 2 u(t-1) + u(t-2))/4, which cancels it (run.steady_tol in SCENE_KEYS.md), but "
        "the column fluxes alternate by +-5.5 % at N = 8 (the same number in an independent numpy "
        "D2Q9 implementation), so it is a property of the scheme and not of this solver; the "
        "column-flux threshold is what rejects it.",
        "Variant (b) starts impulsively (the inlet velocity from the first step), which excites the "
        "period-2 staggered mode; the field residual of the filtered steady check does not see it, and "
        "a run stopped on it keeps the mode in its final fields (column flux deviation 1.3e-7 at N = 32, "
        "30003 steps). The runs stop instead on the column flux itself: its estimated iteration error "
        "(the transient left plus the period-2 amplitude, `iteration_error_flux` = twice the solver's "
        "estimate) below 2 x steady_tol, which the mode must have decayed to (`period2_amplitude`). "
        "`flux_dev_mean2` is the same deviation over the mean of the two steps after the stop "
        "(output.mean_last = 2), in which the mode cancels.",
        "Round-off floor: each run is repeated with the same step count and its driving perturbed by a "
        "relative eps (dP by 2^-30, since the lattice density is 1 + O(1e-7); U by 1e-14): the change of "
        "each figure is its sensitivity to round-off. The flux deviation of the steady state (about "
        "3e-11 at N = 32, 1.2e-10 at N = 64) is itself round-off (its exact value is 0) but moves far "
        "less than that under the perturbation: a systematic rounding of the column sums, not noise.",
        "The compressible LB solution has rho u constant along the channel, so u and the "
        "pressure slope vary with the density by O(dP/(rho0 c_s^2)); that ratio (column "
        "`drho_over_rho0`) falls as 1/N^2 under diffusive scaling, so it does not spoil the order.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
