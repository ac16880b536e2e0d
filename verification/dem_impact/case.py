#!/usr/bin/python3
"""Elastic normal impact of two disks and of a disk on a wall (linear spring, no damping).

Physics
    Two free disks i, j approach head-on with relative speed v (or one disk hits a fixed wall).
    While they overlap by delta = r_i + r_j - |x_j - x_i| > 0 (r - s for a wall at distance s),
    the normal force is the paper's purely elastic law Fn = kn delta (section 2.1), with
    kn = (kn/d) d, d = r_i + r_j (d = 2 r at a wall; solver/dem/contact_law.hpp). The relative
    motion is then a harmonic oscillator of reduced mass m* = m_i m_j / (m_i + m_j) (m* = m at a
    wall) and frequency w0 = sqrt(kn / m*): half a sine wave, delta(t) = (v / w0) sin(w0 t).
    Scenes: impact_pair.toml (disk-disk), impact_wall.toml (disk-wall), paper parameters
    kn/d = 150e6 N/m^2, r = 2.53e-4 m, 2650 kg/m^3, unit thickness, v = 0.01 m/s.

Reference (analytic linear spring; e.g. Chung & Ooi, Granular Matter 13, 643 (2011), test 1;
Schaefer, Dippel & Wolf, J. Phys. I France 6, 5 (1996))
    contact duration     t_c        = pi sqrt(m* / kn)
    maximum overlap      delta_max  = v sqrt(m* / kn)
    rebound speed ratio  v' / v     = 1 (elastic)

Measured
    From particles_series.csv written every step: the overlap delta_k at every step; contact
    onset and end are the sign changes of delta located inside the step by linear interpolation
    between the two samples (not counted in whole steps); the peak overlap is the vertex of the
    parabola through the largest sample and its neighbours; the rebound ratio is the relative
    normal speed after separation over that before. Errors |measured / reference - 1| against
    N = t_c / dt = 10, 20, 50, 100, 200, 500, 1000, with pair-wise and least-squares observed
    orders. The onset is put at a fraction PHASES of a step, and the step is dt = t_c / (N - f)
    for f in END_SHIFTS, which moves the end of the contact by a fraction f of a step relative to
    its onset; the worst of these is reported at each nominal N (every dt used is >= t_c / N).
    Why both: when t_c / dt is a whole number the onset and end fall at the same fraction of a
    step and their O(dt^2) errors cancel, which would make the rebound look third order.
    Variants: equal disks, unequal disks (r_j = 1.5 r_i, rho_j = 2 rho_i: checks m* and
    d = r_i + r_j), disk on wall; gate: disk mass convention; full: disk and sphere.
    Figure: total energy kinetic + elastic (timeseries.csv, every step) during the contact.

Thresholds (named constants below)
    worst relative error of duration, peak overlap and rebound ratio:
        <= LIMIT_N100 = 1e-2 at N = 100, <= LIMIT_N1000 = 1e-3 at N = 1000;
    least-squares observed order of the duration, peak-overlap and rebound errors >= ORDER_MIN = 1.9
    (velocity Verlet is second order; Hairer, Lubich & Wanner, Geometric Numerical
    Integration, 2nd ed. (2006), ch. I.1).
    Error budget (harness/budget.py): each judged error at N = 100 and 1000 with its discretization
    (time-step) error against the analytic reference, its iteration error "n/a: transient" and its
    round-off floor: the run at onset phase 0.37, f = 0 repeated with kn/d x (1 + 1e-14) (the same
    dimensionless impact: t_c and dt scale with it), |error - error of that run|; round-off <= 1 %
    of the discretization error.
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

TITLE = "DEM: elastic normal impact, disk-disk and disk-wall (linear spring)"
SCENE_PAIR = HERE / "impact_pair.toml"
SCENE_WALL = HERE / "impact_wall.toml"
N_SWEEP = [10, 20, 50, 100, 200, 500, 1000]          # N = t_c / dt
PHASES = (0.1, 0.37, 0.8)     # contact onset at (FREE_STEPS + phase) dt: inside a step
END_SHIFTS = (0.0, 0.25, 0.5, 0.75)  # dt = t_c / (N - f): the contact end moves by f of a step
FREE_STEPS = 5                # whole steps of free flight before the onset
AFTER_STEPS = 8               # free-flight steps after the contact (rebound speed)
CONVENTIONS = {"gate": ("disk",), "full": ("disk", "sphere")}

# --- thresholds, next to the reference they check ----------------------------------------
LIMIT_N100 = 1e-2    # relative error at dt = t_c / 100 (acceptance criterion)
LIMIT_N1000 = 1e-3   # relative error at dt = t_c / 1000 (acceptance criterion)
ORDER_MIN = 1.9      # velocity Verlet: second order (Hairer, Lubich & Wanner 2006)

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",))

REFERENCE = {
    "description": "Head-on elastic impact with the linear normal spring Fn = kn delta (paper "
                   "2.1), kn = (kn/d)(r_i + r_j) (2r at a wall): contact duration t_c = pi "
                   "sqrt(m*/kn), peak overlap v sqrt(m*/kn), rebound speed ratio 1, with m* the "
                   "reduced mass (m at a wall). Contact onset and end located inside the step by "
                   "linear interpolation of the overlap sampled every step.",
    "source": "Analytic linear-spring impact: Chung & Ooi, Granular Matter 13, 643-656 (2011), "
              "test 1; Schaefer, Dippel & Wolf, J. Phys. I France 6, 5-20 (1996); contact law: "
              "Lominé, Sibille & Marot, ComGeo II 2011 (A coupled discrete element - lattice Boltzmann method "
              "to investigate internal erosion in soil), section 2.1",
}
CASE = Case("dem_impact", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)

R = 2.53e-4          # m, radius of disk 0 (paper d_mean / 2)
RHO = 2650.0         # kg/m^3
V = 0.01             # m/s, relative approach speed (as in the scenes)
X0 = 0.004           # m, x of disk 0 in impact_pair.toml
CONFIGS = {  # key: (label, wall?, r1/r0, rho1/rho0)
    "pair": ("disk-disk, equal disks", False, 1.0, 1.0),
    "pair_unequal": ("disk-disk, r_j = 1.5 r_i, rho_j = 2 rho_i", False, 1.5, 2.0),
    "wall": ("disk-wall", True, None, None),
}


def analytic(cfg, convention, kn_over_d):
    """(t_c, delta_max, m*, kn) of the linear spring impact."""
    _, wall, fr, frho = CONFIGS[cfg]
    m0, _ = dem.mass_properties(convention, R, RHO)
    if wall:
        m_eff, d = m0, 2.0 * R                          # wall: m* = m, d = 2 r
    else:
        m1, _ = dem.mass_properties(convention, fr * R, frho * RHO)
        m_eff, d = m0 * m1 / (m0 + m1), R + fr * R      # m* = m_i m_j / (m_i + m_j), d = r_i + r_j
    kn = kn_over_d * d                                  # kn = (kn/d) d (paper 2.1, 2.4)
    return math.pi * math.sqrt(m_eff / kn), V * math.sqrt(m_eff / kn), m_eff, kn  # t_c, v sqrt(m*/kn)


def one_run(case, cfg, convention, n, phase, shift, kn_over_d, tag=""):
    """One impact; tag (a round-off run): kn/d passed to the solver too, out folder suffixed."""
    _, wall, fr, frho = CONFIGS[cfg]
    t_c, dmax, _, _ = analytic(cfg, convention, kn_over_d)
    out = case.work / f"{cfg}_{convention}" / f"N{n}_phase{phase}_shift{shift}{tag}"
    im = dem.normal_impact(case.lbde, SCENE_WALL if wall else SCENE_PAIR, out, wall, R, V, t_c / (n - shift),
                              phase, n,
                              r1=0.0 if wall else fr * R, rho1=None if wall else frho * RHO, x0=X0,
                              sets={"dem.mass_convention": convention,
                                    **({"dem.kn_over_d": kn_over_d} if tag else {})}, free_steps=FREE_STEPS,
                              after_steps=AFTER_STEPS)
    errs = {"duration": abs(im.duration / t_c - 1.0), "overlap": abs(im.max_overlap / dmax - 1.0),
            "rebound": abs(im.velocity_ratio - 1.0)}
    inside = (im.t >= im.t_on) & (im.t <= im.t_off)
    e0 = im.energy[0]
    errs["energy_dev"] = float(np.max(np.abs(im.energy[inside] - e0)) / e0) if inside.any() else 0.0
    return im, errs


def body(case):
    kn_over_d = runner.read_scene(SCENE_PAIR)["dem"]["kn_over_d"]
    assert runner.read_scene(SCENE_WALL)["dem"]["kn_over_d"] == kn_over_d
    variants, thr, conv_series, runs_all = [], [], [], []
    energy_plot, overlap_plot = {}, {}
    bud, eps = budget.Budget(), budget.ROUNDOFF_PERTURBATION
    for convention in CONVENTIONS[case.mode]:
        for cfg, (label, *_rest) in CONFIGS.items():
            worst = {q: [] for q in ("duration", "overlap", "rebound", "energy_dev")}
            runs = []
            for n in N_SWEEP:
                per_phase = []
                for phase, shift in ((p, f) for p in PHASES for f in END_SHIFTS):
                    im, errs = one_run(case, cfg, convention, n, phase, shift, kn_over_d)
                    per_phase.append(errs)
                    if n in (100, 1000) and phase == PHASES[1] and shift == 0.0:  # round-off run
                        _, ro_errs = one_run(case, cfg, convention, n, phase, shift, kn_over_d * (1.0 + eps),
                                             tag="_roundoff")
                        roundoff = {q: abs(ro_errs[q] - errs[q]) for q in ("duration", "overlap", "rebound")}
                    runs_all.append(im.run)
                    if convention == "disk" and phase == PHASES[1] and shift == 0.0:
                        if cfg == "pair":
                            energy_plot[n] = im
                        overlap_plot[(cfg, n)] = im
                runs.append(im.run)
                for q in worst:
                    worst[q].append(max(e[q] for e in per_phase))
                if n in (100, 1000):
                    for q, qname in (("duration", "contact duration"), ("overlap", "peak overlap"),
                                     ("rebound", "rebound ratio")):
                        bud.add(f"{label}, {convention} convention: {qname} relative error", n, worst[q][-1],
                                worst[q][-1], "analytic (linear spring)", None, roundoff[q])
            name = f"{label}, {convention} convention"
            orders = {q: analysis.pair_orders(N_SWEEP, worst[q]) for q in ("duration", "overlap", "rebound")}
            err_max = [max(worst["duration"][k], worst["overlap"][k], worst["rebound"][k])
                       for k in range(len(N_SWEEP))]
            extras = [{"err_duration": worst["duration"][k], "order_duration": orders["duration"][k],
                       "err_max_overlap": worst["overlap"][k], "order_overlap": orders["overlap"][k],
                       "err_rebound": worst["rebound"][k], "order_rebound": orders["rebound"][k],
                       "energy_dev_in_contact": worst["energy_dev"][k]} for k in range(len(N_SWEEP))]
            variants.append({"name": name + " (error = worst of the three, worst onset phase and end shift)",
                             "rows": report.make_rows(N_SWEEP, err_max, runs, extras)})
            for q, qname in (("duration", "contact duration"), ("overlap", "peak overlap"),
                             ("rebound", "rebound ratio")):
                e100, e1000 = worst[q][N_SWEEP.index(100)], worst[q][N_SWEEP.index(1000)]
                thr.append(th.at_most(f"{name}: {qname} relative error at N = 100", e100, LIMIT_N100))
                thr.append(th.at_most(f"{name}: {qname} relative error at N = 1000", e1000, LIMIT_N1000))
            for q, qname in (("duration", "contact duration"), ("overlap", "peak overlap"),
                             ("rebound", "rebound ratio")):
                thr.append(th.at_least(f"{name}: LSQ observed order of the {qname} error, N = 10..1000",
                                       analysis.observed_order(N_SWEEP, worst[q]), ORDER_MIN))
            for q, qname in (("duration", "duration"), ("overlap", "peak overlap"), ("rebound", "rebound ratio")):
                conv_series.append({"label": f"{cfg} {convention}: {qname}", "N": N_SWEEP, "error": worst[q],
                                    "order": analysis.observed_order(N_SWEEP, worst[q])})
    thr.append(bud.roundoff_threshold())
    variants.append(bud.variant(roundoff=f"|error - error of the run at onset phase {PHASES[1]}, f = 0 with kn/d x "
                                         f"(1 + {eps:g})| (same dimensionless impact)"))
    case.add_figure("convergence.png", figures.convergence_figure(
        conv_series, xlabel="N = t_c / dt [-]", ylabel="relative error |measured/analytic - 1| [-]",
        guide_order=2.0, title="Elastic impact: error against time step (worst phase)"),
                    "Relative errors of the contact duration, the peak "
                 "overlap and the rebound speed ratio against N = t_c/dt (log-log), worst over the onset "
                 f"phases {PHASES} and end shifts {END_SHIFTS} (dt = t_c/(N - f)), with the least-squares "
                 "slope; dotted: slope -2 guide.")

    t_c_pair = analytic("pair", "disk", kn_over_d)[0]
    fig, axes = figures.plt.subplots(1, 2, figsize=(11.0, 4.2))
    for n in (10, 20, 100, 1000):
        im = energy_plot[n]
        e0 = im.energy[0]
        x = (im.t - im.t_on) / t_c_pair
        if n <= 20:
            axes[0].plot(x, im.energy / e0, ".-", ms=3, lw=0.8, label=f"N = t_c/dt = {n}")
        axes[1].plot(x, (im.energy - e0) / e0 * n**2, "-", lw=1.0, label=f"N = {n}")
    axes[0].set_ylabel("(E_kin + E_el) / E_0 [-]")
    axes[0].set_title("total energy during the contact", fontsize=10)
    axes[1].set_ylabel("(E_kin + E_el - E_0) / E_0 x N^2 [-]")
    axes[1].set_title("deviation scaled by N^2 = (t_c/dt)^2", fontsize=10)
    for ax in axes:
        ax.axvline(0.0, color="0.5", lw=0.8, ls=":")
        ax.axvline(1.0, color="0.5", lw=0.8, ls=":")
        ax.set_xlabel("(t - t_on) / t_c [-]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    case.add_figure("energy.png", fig,
                    "Total energy kinetic + elastic (timeseries.csv, every step) "
                 "relative to the initial kinetic energy E_0 during the disk-disk contact (dotted: analytic "
                 "onset and end), onset phase 0.37. Left: E/E_0 at the two coarsest steps. Right: the "
                 "deviation times N^2 for N = 10 ... 1000: the curves collapse, i.e. the energy error inside "
                 "the contact is O((dt/t_c)^2) (velocity Verlet conserves a shadow energy). Here t_c/dt is a "
                 "whole number, so what is left after the contact nearly cancels; for other steps it is "
                 "O((dt/t_c)^2) too (rebound-ratio error).")

    fig, ax = figures._new("Overlap history against the analytic half sine (disk convention, N = 10)")
    tt = np.linspace(0.0, 1.0, 200)
    ax.plot(tt, np.sin(math.pi * tt), "k-", lw=1.2, label="analytic sin(pi t/t_c) in contact")
    ax.plot([-0.3, 0.0], [-0.3 * math.pi, 0.0], "k--", lw=0.8, label="analytic free flight")
    ax.plot([1.0, 1.3], [0.0, -0.3 * math.pi], "k--", lw=0.8)
    for k, cfg in enumerate(CONFIGS):
        im = overlap_plot[(cfg, 10)]
        t_c, dmax, _, _ = analytic(cfg, "disk", kn_over_d)
        ax.plot((im.t - im.t_on) / t_c, im.overlap / dmax, figures.MARKERS[k], ms=5, mfc="none",
                label=f"{CONFIGS[cfg][0]}, samples")
    ax.set_xlim(-0.3, 1.3)
    ax.set_ylim(-1.2, 1.2)
    ax.set_xlabel("(t - t_on) / t_c [-]")
    ax.set_ylabel("overlap delta / (v sqrt(m*/kn)) [-]")
    ax.legend(fontsize=8)
    case.add_figure("overlap.png", fig,
                    "Overlap sampled every step at the coarsest step "
                 "dt = t_c/10 (markers, time from the interpolated onset) against the analytic half "
                 "sine (v/w0) sin(w0 t); all three configurations collapse in these units.")

    scene = runner.read_scene(SCENE_PAIR)
    t_c_wall, dmax_wall, m_wall, kn_wall = analytic("wall", "disk", kn_over_d)
    _, dmax_pair, m_pair, kn_pair = analytic("pair", "disk", kn_over_d)
    params = {"kn/d": f"{kn_over_d:g} N/m^2", "radius r_i": f"{R:g} m", "density": f"{RHO:g} kg/m^3",
              "thickness": f"{scene['dem']['thickness']:g} m", "approach speed v": f"{V:g} m/s",
              "disk-disk (equal, disk conv.): kn, m*, t_c, delta_max":
                  f"{kn_pair:.4g} N/m, {m_pair:.4g} kg, {t_c_pair:.4g} s, {dmax_pair:.4g} m",
              "disk-wall (disk conv.): kn, m*, t_c, delta_max":
                  f"{kn_wall:.4g} N/m, {m_wall:.4g} kg, {t_c_wall:.4g} s, {dmax_wall:.4g} m",
              "N = t_c/dt (nominal)": str(N_SWEEP), "onset phases (fraction of a step)": str(PHASES),
              "end shifts f (dt = t_c/(N - f))": str(END_SHIFTS),
              "mass conventions": str(CONVENTIONS[case.mode]), "restitution": scene["dem"]["restitution"],
              "local damping": scene["dem"]["local_damping"]}
    notes = [
        dem.convention_note(CONVENTIONS[case.mode], "none (dem.restitution = 1, no dashpot; "
                               "dem.local_damping = 0)", runs_all,
                               "these are two-disk runs, so the figure is dominated by per-step overhead"),
        "Contact onset and end are the zero crossings of the overlap sampled every step "
        "(output.particle_series_every = 1), located inside the step by linear interpolation; the peak "
        "overlap is the vertex of the three-point parabola. The reported error at each nominal N is the worst "
        f"over the onset phases {PHASES} (fraction of a step at which the disks touch) and the steps "
        f"dt = t_c/(N - f), f in {END_SHIFTS} (which move the contact end within the step), so no lucky "
        "alignment of the contact with the step grid enters the verdict.",
        "Observed behaviour: the contact duration error is -(pi/N)^2/24 = -0.41/N^2, the frequency shift of "
        "velocity Verlet, w_num = (2/dt) asin(w dt/2) (Hairer, Lubich & Wanner 2006); the peak overlap and the "
        "rebound ratio errors are second order with constants that depend on where in the step the contact "
        "starts and ends. When t_c/dt is a whole number (f = 0) the onset and end errors of the rebound cancel "
        "and it looks third order; the other end shifts show the true second order.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
