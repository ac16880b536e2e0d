#!/usr/bin/python3
"""Damped normal impact: the requested restitution coefficient is recovered (linear spring-dashpot).

Physics
    Head-on impact of two free disks (or of a disk on a fixed wall) with the linear normal
    spring Fn = kn delta of the paper (section 2.1) plus the normal viscous dashpot of
    dem.restitution = e < 1: F = kn delta + c d(delta)/dt with c = 2 zeta sqrt(m* kn) and
    zeta = -ln e / sqrt(pi^2 + ln^2 e) (solver/dem/damping.hpp, material.cpp). During the
    contact the relative motion is a damped harmonic oscillator of reduced mass
    m* = m_i m_j / (m_i + m_j) (m* = m at a wall), kn = (kn/d) d, d = r_i + r_j (2 r at a wall).
    The contact ends when the overlap returns to zero (the dashpot force is then tensile; the
    law does not clip it, so the classical closed form holds exactly).
    Scenes: damped_pair.toml, damped_wall.toml (paper parameters: kn/d = 150e6 N/m^2,
    r = 2.53e-4 m, 2650 kg/m^3, unit thickness; approach speed 0.01 m/s).

Reference (linear spring-dashpot; Tsuji, Tanaka & Ishida, Powder Technol. 71, 239 (1992);
Schaefer, Dippel & Wolf, J. Phys. I France 6, 5 (1996); Chung & Ooi, Granular Matter 13, 643
(2011), test 2)
    contact duration   t_c = pi / sqrt(kn/m* - (c / 2m*)^2)
    restitution        e   = exp(-c t_c / 2m*)          (= the requested dem.restitution)

Measured
    From particles_series.csv every step: onset and end of the contact at the sign changes of
    the overlap, located inside the step by linear interpolation; e_measured = relative normal
    speed after / before the contact. Errors |e_measured / e - 1| and |duration / t_c - 1| for
    e = 0.2, 0.3, ..., 0.9 against N = t_c / dt = 10 ... 1000 (t_c the damped duration), with
    the pair-wise observed order. Variants: equal disks, unequal disks (r_j = 1.5 r_i,
    rho_j = 2 rho_i), disk on wall. The onset is put at a fraction PHASES of a step and the step
    is dt = t_c / (N - f), f in END_SHIFTS, which moves the contact end within the step; the worst
    is reported at each nominal N (all dt >= t_c / N). Full mode adds the sphere mass convention,
    more onset phases and end shifts.
    The engine's critical-step bound, reduced by the dashpot, refuses the coarsest steps for
    strong damping; those runs use dem.force_dt = true and are marked `forced` (they are the
    resolution study's coarse end, not recommended settings).

Thresholds (named constants below), worst over e = 0.2 ... 0.9
    restitution and contact duration relative error <= LIMIT_N100 = 1e-2 at N = 100 and
    <= LIMIT_N1000 = 1e-3 at N = 1000 (acceptance criteria);
    least-squares observed order of the restitution error over N = 50 ... 1000 >= ORDER_MIN = 1.9
    (velocity Verlet with a second-order velocity estimate in the dashpot; the coarsest, forced
    steps are left out of the fit).
    Error budget (harness/budget.py): the four judged worst-over-e errors of each configuration with
    their discretization (time-step) error against the analytic spring-dashpot, iteration error
    "n/a: transient" and round-off floor: the run of the worst e at onset phase 0.37, f = 0 repeated
    with kn/d x (1 + 1e-14) (the same dimensionless impact), |error - error of that run|; round-off
    <= 1 % of the discretization error.

Status
    The restitution criterion fails for strong damping (e <= 0.3) once the contact end is not
    aligned with the step grid: the error is first order in dt (the dashpot force jumps at the
    onset and end of the contact, which the engine switches at whole steps). The report says so
    with the numbers; the limits are the acceptance criteria and stay as they are.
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

TITLE = "DEM: damped normal impact, restitution coefficient (linear spring-dashpot)"
SCENE_PAIR = HERE / "damped_pair.toml"
SCENE_WALL = HERE / "damped_wall.toml"
RESTITUTIONS = (0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
N_SWEEP = [10, 20, 50, 100, 200, 500, 1000]          # N = t_c / dt, t_c the damped duration
N_ORDER_FIT = [50, 100, 200, 500, 1000]               # asymptotic range for the LSQ order
PHASES = {"gate": (0.37,), "full": (0.1, 0.37, 0.8)}  # contact onset at (5 + phase) dt
END_SHIFTS = {"gate": (0.0, 0.5), "full": (0.0, 0.25, 0.5, 0.75)}  # dt = t_c/(N - f): end moves by f
CONVENTIONS = {"gate": ("disk",), "full": ("disk", "sphere")}
SAWTOOTH_E = (0.2, 0.5, 0.9)    # restitutions of the end-shift figure

# --- thresholds, next to the reference they check ----------------------------------------
LIMIT_N100 = 1e-2    # relative error at dt = t_c / 100 (acceptance criterion)
LIMIT_N1000 = 1e-3   # relative error at dt = t_c / 1000 (acceptance criterion)
ORDER_MIN = 1.9      # second-order scheme (velocity Verlet, Hairer, Lubich & Wanner 2006)

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
# Rows of one N are told apart by e (row_id); the default tolerances otherwise.
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("e", "figure"))

REFERENCE = {
    "description": "Head-on impact with the linear spring-dashpot F = kn delta + c d(delta)/dt, "
                   "c = 2 zeta sqrt(m* kn), zeta = -ln e / sqrt(pi^2 + ln^2 e): the rebound speed "
                   "ratio must equal the requested dem.restitution e = exp(-c t_c / 2m*), and the "
                   "contact last t_c = pi / sqrt(kn/m* - (c/2m*)^2). Onset and end located inside "
                   "the step by linear interpolation of the overlap sampled every step.",
    "source": "Tsuji, Tanaka & Ishida, Powder Technol. 71, 239-250 (1992); Schaefer, Dippel & Wolf, "
              "J. Phys. I France 6, 5-20 (1996); Chung & Ooi, Granular Matter 13, 643-656 (2011), test 2",
}
CASE = Case("dem_damped_impact", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)

R = 2.53e-4          # m, radius of disk 0
RHO = 2650.0         # kg/m^3
V = 0.01             # m/s, relative approach speed
X0 = 0.004           # m, x of disk 0 in damped_pair.toml
CONFIGS = {  # key: (label, wall?, r1/r0, rho1/rho0)
    "pair": ("disk-disk, equal disks", False, 1.0, 1.0),
    "pair_unequal": ("disk-disk, r_j = 1.5 r_i, rho_j = 2 rho_i", False, 1.5, 2.0),
    "wall": ("disk-wall", True, None, None),
}


def analytic(cfg, convention, kn_over_d, e):
    """(t_c, c, m*) of the damped linear spring-dashpot contact."""
    _, wall, fr, frho = CONFIGS[cfg]
    m0, _ = dem.mass_properties(convention, R, RHO)
    if wall:
        m_eff, d = m0, 2.0 * R                          # wall: m* = m, d = 2 r
    else:
        m1, _ = dem.mass_properties(convention, fr * R, frho * RHO)
        m_eff, d = m0 * m1 / (m0 + m1), R + fr * R      # m* = m_i m_j / (m_i + m_j), d = r_i + r_j
    kn = kn_over_d * d                                  # kn = (kn/d) d (paper 2.1, 2.4)
    c = 2.0 * dem.damping_ratio(e) * math.sqrt(m_eff * kn)          # c = 2 zeta sqrt(m* kn)
    t_c = math.pi / math.sqrt(kn / m_eff - (c / (2.0 * m_eff)) ** 2)   # damped half period
    e_formula = math.exp(-c * t_c / (2.0 * m_eff))                     # e = exp(-c t_c / 2m*)
    assert abs(e_formula - e) < 1e-12, (e, e_formula)  # zeta(e) inverts e(zeta) exactly
    return t_c, c, m_eff


def body(case):
    kn_over_d = runner.read_scene(SCENE_PAIR)["dem"]["kn_over_d"]
    assert runner.read_scene(SCENE_WALL)["dem"]["kn_over_d"] == kn_over_d
    phases = PHASES[case.mode]
    variants, thr, runs_all, forced = [], [], [], []
    curves = {}    # (cfg, convention, e) -> error lists over N_SWEEP
    ratio_at = {}  # (cfg, convention, e, N) -> measured rebound ratio at the onset phase 0.37
    bud, eps = budget.Budget(), budget.ROUNDOFF_PERTURBATION

    def impact(cfg, convention, e, n, phase, shift, kn, tag=""):
        """One impact (tag: a round-off run, kn/d passed to the solver); (Impact, t_c)."""
        _, wall, fr, frho = CONFIGS[cfg]
        t_c, _, _ = analytic(cfg, convention, kn, e)
        out = case.work / f"{cfg}_{convention}" / f"e{e}_N{n}_phase{phase}_shift{shift}{tag}"
        return dem.normal_impact(
            case.lbde, SCENE_WALL if wall else SCENE_PAIR, out, wall, R, V, t_c / (n - shift), phase, n,
            r1=0.0 if wall else fr * R, rho1=None if wall else frho * RHO, x0=X0,
            sets={"dem.mass_convention": convention, "dem.restitution": e,
                  **({"dem.kn_over_d": kn} if tag else {})}, force_if_refused=True), t_c
    for convention in CONVENTIONS[case.mode]:
        for cfg, (label, wall, fr, frho) in CONFIGS.items():
            rows = []
            worst = {"e100": 0.0, "e1000": 0.0, "d100": 0.0, "d1000": 0.0, "order": math.inf}
            worst_e = {}  # key of worst -> the e it comes from
            for e in RESTITUTIONS:
                t_c, _, _ = analytic(cfg, convention, kn_over_d, e)
                err_e, err_d, err_q, runs, flags = [], [], [], [], []
                for n in N_SWEEP:
                    ee, ed, eq, refused = 0.0, 0.0, 0.0, False
                    for phase, shift in ((p, f) for p in phases for f in END_SHIFTS[case.mode]):
                        out = case.work / f"{cfg}_{convention}" / f"e{e}_N{n}_phase{phase}_shift{shift}"
                        im = dem.normal_impact(
                            case.lbde, SCENE_WALL if wall else SCENE_PAIR, out, wall, R, V, t_c / (n - shift),
                            phase, n,
                            r1=0.0 if wall else fr * R, rho1=None if wall else frho * RHO, x0=X0,
                            sets={"dem.mass_convention": convention, "dem.restitution": e},
                            force_if_refused=True)
                        runs_all.append(im.run)
                        if phase == 0.37 and shift == 0.0:
                            ratio_at[(cfg, convention, e, n)] = im.velocity_ratio
                        if im.run.forced:
                            refused = True
                            forced.append((cfg, convention, e, n, im.run.refusal))
                        ts = dem.timeseries(im.run)
                        e0 = im.energy[0]
                        ee = max(ee, abs(im.velocity_ratio / e - 1.0))
                        ed = max(ed, abs(im.duration / t_c - 1.0))
                        # dissipated energy against the kinetic energy lost, (1 - e^2) E_0
                        eq = max(eq, abs(ts["dem_dissipated"][-1] - (1.0 - e * e) * e0) / e0)
                    err_e.append(ee)
                    err_d.append(ed)
                    err_q.append(eq)
                    runs.append(im.run)
                    flags.append(refused)
                orders = analysis.pair_orders(N_SWEEP, err_e)
                orders_d = analysis.pair_orders(N_SWEEP, err_d)
                for k, n in enumerate(N_SWEEP):
                    rows.append(report.make_row(n, err_e[k], orders[k], runs[k], e=e,
                                                err_duration=err_d[k], order_duration=orders_d[k],
                                                err_dissipated_vs_1_minus_e2=err_q[k], forced_dt=flags[k]))
                i100, i1000 = N_SWEEP.index(100), N_SWEEP.index(1000)
                for key, v in (("e100", err_e[i100]), ("e1000", err_e[i1000]), ("d100", err_d[i100]),
                               ("d1000", err_d[i1000])):
                    if v >= worst[key]:
                        worst_e[key] = e
                    worst[key] = max(worst[key], v)
                fit = [err_e[N_SWEEP.index(n)] for n in N_ORDER_FIT]
                worst["order"] = min(worst["order"], analysis.observed_order(N_ORDER_FIT, fit))
                curves[(cfg, convention, e)] = {"err_e": err_e, "err_d": err_d, "err_q": err_q}
            name = f"{label}, {convention} convention"
            variants.append({"name": name + " (error = |e_measured/e - 1|, worst onset phase and end shift)",
                             "rows": rows})
            for key, n, what in (("e100", 100, "|e_meas/e - 1|"), ("e1000", 1000, "|e_meas/e - 1|"),
                                 ("d100", 100, "|duration/t_c - 1|"), ("d1000", 1000, "|duration/t_c - 1|")):
                e = worst_e[key]  # round-off: that e's run at phase 0.37, f = 0, with kn/d x (1 + eps)
                runs_ro = [impact(cfg, convention, e, n, 0.37, 0.0, k, tag) for k, tag in
                           ((kn_over_d, ""), (kn_over_d * (1.0 + eps), "_roundoff"))]
                if what.startswith("|e"):
                    ro = abs(runs_ro[1][0].velocity_ratio - runs_ro[0][0].velocity_ratio) / e
                else:
                    ro = abs(runs_ro[1][0].duration / runs_ro[1][1] - runs_ro[0][0].duration / runs_ro[0][1])
                bud.add(f"{name}: worst over e of {what} (worst at e = {e:g})", n, worst[key], worst[key],
                        "analytic (linear spring-dashpot)", None, ro)
            thr += [th.at_most(f"{name}: worst over e of |e_meas/e - 1| at N = 100", worst["e100"], LIMIT_N100),
                    th.at_most(f"{name}: worst over e of |e_meas/e - 1| at N = 1000", worst["e1000"], LIMIT_N1000),
                    th.at_most(f"{name}: worst over e of |duration/t_c - 1| at N = 100", worst["d100"], LIMIT_N100),
                    th.at_most(f"{name}: worst over e of |duration/t_c - 1| at N = 1000", worst["d1000"],
                               LIMIT_N1000),
                    th.at_least(f"{name}: smallest over e of the LSQ order of the restitution error, "
                                f"N = {N_ORDER_FIT[0]}..{N_ORDER_FIT[-1]}", worst["order"], ORDER_MIN)]
    thr.append(bud.roundoff_threshold())
    variants.append(bud.variant(roundoff=f"|error - error of the worst e's run at onset phase 0.37, f = 0 with "
                                         f"kn/d x (1 + {eps:g})| (same dimensionless impact)"))
    # e measured against e requested, for three steps (disk convention)
    fig, axes = figures.plt.subplots(1, 2, figsize=(11.0, 4.3))
    ax = axes[0]
    ax.plot([0, 1], [0, 1], "k-", lw=1.0, label="e_measured = e (reference)")
    for k, n in enumerate((10, 20, 100)):
        for j, cfg in enumerate(("pair", "wall")):
            em = [ratio_at[(cfg, "disk", e, n)] for e in RESTITUTIONS]
            ax.plot(RESTITUTIONS, em, figures.MARKERS[2 * k + j], ms=5, mfc="none",
                    label=f"{CONFIGS[cfg][0]}, N = {n}")
    ax.set_xlabel("requested restitution e = dem.restitution [-]")
    ax.set_ylabel("measured rebound speed ratio [-]")
    ax.set_title("restitution recovered (disk convention)", fontsize=10)
    ax.legend(fontsize=7)
    ax = axes[1]
    for k, e in enumerate(RESTITUTIONS):
        ax.loglog(N_SWEEP, np.maximum(curves[("pair", "disk", e)]["err_e"], figures.TINY),
                  figures.MARKERS[k % len(figures.MARKERS)] + "-", ms=4, mfc="none", lw=0.8, label=f"e = {e}")
    n_arr = np.array(N_SWEEP, dtype=float)
    ax.loglog(n_arr, 1e-2 * (n_arr / 10.0) ** -2, "k:", lw=1.0, label="slope -2 guide")
    ax.plot([100, 1000], [LIMIT_N100, LIMIT_N1000], "rv", ms=8, label="acceptance limits")
    ax.set_xlabel("N = t_c / dt [-]")
    ax.set_ylabel("|e_measured / e - 1| [-]")
    ax.set_title("restitution error, disk-disk (disk convention)", fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    for a in axes:
        a.grid(True, which="both", alpha=0.3)
    case.add_figure("restitution.png", fig,
                    "Left: measured rebound speed ratio against the "
                 "requested dem.restitution for dt = t_c/10, t_c/20 and t_c/100 (line: identity). Right: relative "
                 "error of the restitution against N = t_c/dt for each e (disk-disk), with the acceptance "
                 "limits at N = 100 and 1000 (red triangles) and a slope -2 guide.")

    fig, ax = figures._new("Contact duration error and energy bookkeeping, disk-disk (disk convention)")
    for k, e in enumerate((0.2, 0.5, 0.9)):
        c = curves[("pair", "disk", e)]
        ax.loglog(N_SWEEP, np.maximum(c["err_d"], figures.TINY), figures.MARKERS[k] + "-", ms=4, mfc="none",
                  label=f"|duration/t_c - 1|, e = {e}")
        ax.loglog(N_SWEEP, np.maximum(c["err_q"], figures.TINY), figures.MARKERS[k] + "--", ms=4, lw=0.8,
                  label=f"|dissipated - (1-e^2) E_0| / E_0, e = {e}")
    ax.set_xlabel("N = t_c / dt [-]")
    ax.set_ylabel("relative error [-]")
    ax.legend(fontsize=7)
    case.add_figure("duration_energy.png", fig,
                    "Relative error of the contact duration against the "
                 "damped half period t_c = pi/sqrt(kn/m* - (c/2m*)^2) (solid), and of the dashpot dissipation "
                 "booked by the engine (timeseries dem_dissipated) against the kinetic energy lost in the "
                 "exact impact, (1 - e^2) E_0 (dashed), against N.")

    # where the contact ends inside the step: a finer sweep of the end shift at N = 100 and 1000
    fig, ax = figures._new("Restitution error against where the contact ends in the step (disk-disk, disk conv.)")
    shifts = [k / 10 for k in range(10)]
    for k, e in enumerate(SAWTOOTH_E):
        t_c, _, _ = analytic("pair", "disk", kn_over_d, e)
        for j, n in enumerate((100, 1000)):
            err = []
            for f in shifts:
                im = dem.normal_impact(case.lbde, SCENE_PAIR, case.work / "sawtooth" / f"e{e}_N{n}_f{f}", False, R,
                                          V, t_c / (n - f), 0.37, n, r1=R, x0=X0, sets={"dem.restitution": e},
                                          force_if_refused=True)
                runs_all.append(im.run)
                err.append((im.velocity_ratio / e - 1.0) * n)
            ax.plot(shifts, err, figures.MARKERS[k] + ("-" if j == 0 else "--"), ms=4, mfc="none", color=f"C{k}",
                    label=f"e = {e}, N = {n}")
    ax.set_xlabel("end shift f: dt = t_c / (N - f) [-]")
    ax.set_ylabel("(e_measured / e - 1) x N [-]")
    ax.legend(fontsize=7, ncol=2)
    case.add_figure("end_phase.png", fig,
                    "Restitution error times N against the end shift f "
                 "(dt = t_c/(N - f) moves the end of the contact by f of a step; onset phase 0.37). The curves for "
                 "N = 100 and N = 1000 coincide: the error is first order in dt, with a sawtooth jump where the "
                 "contact end crosses a step. Only f = 0 (t_c/dt a whole number) is small: there the errors of "
                 "onset and end cancel. Cause: the dashpot force c d(delta)/dt is not zero when the overlap is "
                 "(it jumps to c v at the onset and from -c e v at the end), and the engine switches the contact "
                 "on and off at whole steps, so a fraction of a step of a finite force is missed or added.")

    t_c_ex, c_ex, m_ex = analytic("pair", "disk", kn_over_d, 0.5)
    params = {"kn/d": f"{kn_over_d:g} N/m^2", "radius r_i": f"{R:g} m", "density": f"{RHO:g} kg/m^3",
              "approach speed v": f"{V:g} m/s", "restitutions e": str(RESTITUTIONS), "N = t_c/dt": str(N_SWEEP),
              "onset phases": str(phases), "end shifts f (dt = t_c/(N - f))": str(END_SHIFTS[case.mode]),
              "mass conventions": str(CONVENTIONS[case.mode]),
              "example (equal disks, e = 0.5): m*, c, t_c": f"{m_ex:.4g} kg, {c_ex:.4g} N s/m, {t_c_ex:.4g} s",
              "runs with dem.force_dt (step refused by the bound)": len(forced)}
    forced_n = sorted({(f[0], f[1], f[2], f[3]) for f in forced})
    notes = [
        dem.convention_note(CONVENTIONS[case.mode],
                               "normal viscous dashpot of dem.restitution = e (c = 2 zeta sqrt(m* kn), normal "
                               "direction only); no local damping (dem.local_damping = 0)", runs_all,
                               "two-disk runs: per-step overhead dominates"),
        "The dashpot lowers the engine's critical-step bound (factor sqrt(1 + (beta w)^2) - beta w applied to the "
        "worst-case Gershgorin frequency of a disk with all its possible neighbours), so for strong damping the "
        "coarsest steps of the sweep exceed dem.safety x dt_crit and lbde refuses them (exit 2 naming dem.dt). "
        f"Those {len(forced_n)} (configuration, convention, e, N) points ran with dem.force_dt = true "
        f"(column forced_dt); {sum(f[3] in (100, 1000) for f in forced_n)} of them at N = 100 or 1000. Forced: "
        + ", ".join(f"{f[0]}/{f[1]}/e={f[2]}/N={f[3]}" for f in forced_n) + "." if forced_n else
        "No step of the sweep was refused by the critical-step bound.",
        "The tangential spring and friction play no role (head-on impact, no rotation).",
    ]
    fails = []
    for (cfg, convention, e), c in sorted(curves.items()):
        for n, lim in ((100, LIMIT_N100), (1000, LIMIT_N1000)):
            err = c["err_e"][N_SWEEP.index(n)]
            if err > lim:
                fails.append(f"{cfg}/{convention}/e = {e}/N = {n}: {err:.3g} (limit {lim:g})")
    if fails:
        notes.insert(0, "RESULT: the requested restitution is NOT recovered within the acceptance limits for every "
                     "e and step: " + "; ".join(fails) + ". The error is first order in dt (figure end_phase): "
                     "the dashpot force is finite when the overlap is zero, so switching the contact on and off at "
                     "whole steps misses or adds part of a step of that force. With t_c/dt a whole number (end "
                     "shift f = 0, as in a sweep over dt = t_c/N only) the onset and end errors cancel and the "
                     "criterion is met, which hides the problem. What the engine needs: the dashpot impulse of the "
                     "step in which a contact starts or ends taken over the part of the step the disks actually "
                     "overlap (onset and end located inside the step from the overlaps before and after), or a "
                     "dashpot force that vanishes with the overlap; the limits are the acceptance criteria and are "
                     "not relaxed.")
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
