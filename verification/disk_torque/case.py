#!/usr/bin/python3
"""Torque on a disk rotating in fluid at rest, at a symmetry centre of a periodic box.

Physics
    A disk of radius R rotates at an imposed angular velocity Omega (motion = "imposed") at the centre
    of a square periodic box of side L = 8 R filled with fluid at rest (scene disk_torque.toml:
    R = 0.5 mm, nu = 1e-6 m^2/s, Omega = 4 rad/s, Re = Omega R^2 / nu = 1). The steady torque is
    resisted by the viscous stress; the fluid cannot spin up as a whole in a periodic box (zero net
    circulation), so the steady torque is somewhat larger than in an unbounded fluid.
    The box has 8 R / h nodes per side (even), so its centre is a cell centre: a centre of the
    lattice's quarter-turn symmetry. The mapped disk, the surface velocity omega x r and the D2Q9
    set are all invariant under quarter turns about it, so the net force vanishes by symmetry, and
    any force beyond round-off would be an asymmetry of the coupling.

Reference
    Torque per unit depth on a cylinder rotating in an unbounded fluid, T = 4 pi mu Omega R^2
    (e.g. Batchelor, An Introduction to Fluid Dynamics (1967), sec. 4.5), as a rough reference only
    (the periodic images raise it by ~5 %). The convergence is judged on the solver's own sequences:
    - Bouzidi interpolated bounce-back, R/h = 5, 10, 20 (gate) and 40 (full): pair-wise observed
      orders p = log2(|T_N/2 - T_N| / |T_N - T_2N|) and the Richardson extrapolant
      T_inf = T_f + (T_f - T_m) / (2^p - 1) of the three finest resolutions.
    - Simple (halfway) bounce-back: its staircase changes shape from one resolution to the next, so
      the error is an O(h) term whose coefficient jumps with the sub-grid geometry (Ladd 1994,
      "hydrodynamic radius"); its torque sequence is not monotone in the error and a pair-wise order
      of three resolutions means nothing (on R/h = 10, 20, 40 it comes out as -2.1). Its error is
      measured against the Bouzidi extrapolant (an independent reference of the same problem) on
      octaves of geometrically similar resolutions, R/h = N0 2^k x m / M with N0 = 6: in full mode
      octaves k = 0, 1, 2 of M = 12 resolutions each, m = 12, ..., 23 (R/h = 6, 6.5, ..., 11.5;
      12, 13, ..., 23; 24, 26, ..., 46), in the gate octaves k = 0, 1 of M = 6, m = 6, ..., 11
      (R/h = 6, ..., 11; 12, 14, ..., 22). The size of the staircase error in an octave is its RMS
      over the octave's resolutions: the error jumps pseudo-randomly with the sub-grid geometry, so
      the RMS is a sample estimate, and full mode's twelve resolutions per octave narrow its
      sampling spread (about 1/sqrt(2) of six's). The observed order between octaves
      is p = log2(RMS_k / RMS_k+1).

Measured
    Steady torque and net force from hydro_forces.csv for every run; lambda = 1 (diffusive scaling:
    the lattice surface speed halves with h). Each run stops on its torque (run.steady_quantity =
    torque, steady_tol = TORQUE_TOL = 1e-8: the solver's estimate of the final torque's iteration
    error). The sequences use the moving-wall term with rho0 (coupling.wall_density = rho0); the
    Bouzidi sequence and the first simple octave are run again with the paper's local density.

Thresholds
    |F| / (|T| / R) <= FORCE_LIMIT = 1e-10 for every run (symmetry);
    observed order >= ORDER_MIN = 1 (at least first order, the formal order of bounce-back on a
    curved wall): for Bouzidi the pair-wise order of its three finest resolutions, for simple
    bounce-back the order between its two finest octaves.
    Each resolution's deviation from the Bouzidi extrapolant, the octave maxima (envelope) and the
    extrapolant's ratio to 4 pi mu Omega R^2 are reported.
    Error budget (harness/budget.py; ASME V&V 20, Roache's GCI): every torque and octave RMS error
    with its discretization error (against the Richardson extrapolant; the finest Bouzidi torque:
    its GCI), its estimated iteration error and (Bouzidi) its round-off floor; iteration error
    <= 1 % of the discretization error for every figure, round-off too. The iteration error is also
    measured: the Bouzidi runs R/h <= CARRY_MAX_N and the first simple octave repeated for twice their
    steps (harness budget.carried_settings); the torque's change over the extra steps is within the
    same allowance, and the solver's estimate is at least ESTIMATE_MIN_RATIO = 0.1 of that change
    wherever it is above round-off (an estimate that understates the change is caught).
    Closed-box mass with rho0 and simple bounce-back: |change| <= MASS_LIMIT_RHO0_SIMPLE = 1e-10.
"""
import concurrent.futures
import math
import os
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, budget, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "Rotating disk in a periodic box: torque convergence and symmetric zero force"
SCENE = HERE / "disk_torque.toml"
RESOLUTIONS = {"gate": [5, 10, 20], "full": [5, 10, 20, 40]}  # R / h, Bouzidi (doubling)
OCTAVE_BASE = 6                                                  # simple bounce-back: N0
OCTAVE_STEPS = {"gate": list(range(6, 12)), "full": list(range(12, 24))}  # R/h = N0 2^k m / M, M = len
OCTAVES = {"gate": 2, "full": 3}
FORCE_LIMIT = 1e-10
ORDER_MIN = 1.0
# Steady state: each run stops on its torque (run.steady_quantity = "torque"): the estimated
# iteration error of the final torque, relative, below TORQUE_TOL (SCENE_KEYS.md), ~1e-4 of the
# smallest error against resolution here (1e-4 .. 4e-2).
TORQUE_TOL = 1e-8
# The moving-wall term's density (coupling.wall_density): the sequences use rho0, with which the
# closed box has a steady state (simple bounce-back keeps its mass to round-off); the paper's local
# density (the solver's default) is run beside them for comparison (item 3 of issue 30).
WALL_DENSITY = "rho0"
EXTRA_MAX_N = 20  # the round-off and local-density runs: Bouzidi R/h <= 20 (R/h = 40 would add ~2 x 4 min in full mode)
CARRY_MAX_N = 10  # the carried runs (measured iteration error): Bouzidi R/h <= 10 and the first simple octave
MASS_LIMIT_RHO0_SIMPLE = 1e-10  # |fluid mass change| over a run, rho0 form, simple bounce-back: round-off
LABELS = {"bouzidi": "Bouzidi interpolated bounce-back", "simple": "simple bounce-back (Ladd)"}


def octave_resolutions(k: int, mode: str) -> list:
    """R/h of octave k: integers or halves; the box 8 R/h is then an even node count."""
    steps = OCTAVE_STEPS[mode]
    ns = [OCTAVE_BASE * 2**k * m / len(steps) for m in steps]
    return [int(n) if float(n).is_integer() else n for n in ns]


# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure", "scheme"))

REFERENCE = {
    "description": "Steady hydrodynamic torque on a disk rotating at imposed Omega at the quarter-turn "
                   "symmetry centre of a periodic box, against resolution R/h: the Bouzidi sequence's observed "
                   "order and Richardson extrapolant; simple bounce-back's deviation from that extrapolant and "
                   "its order over octaves of resolutions; the unbounded-fluid torque 4 pi mu Omega R^2 as a "
                   "rough reference; the net force, which must vanish by symmetry.",
    "source": "Batchelor, An Introduction to Fluid Dynamics (1967), sec. 4.5 (rotating cylinder, "
              "T = 4 pi mu Omega R^2 per unit length); Richardson extrapolation, Roache, Verification and "
              "Validation in Computational Science and Engineering (1998); Ladd, J. Fluid Mech. 271 (1994) 285 "
              "(hydrodynamic radius of bounce-back disks)",
}
CASE = Case("disk_torque", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def run_one(case, scheme: str, n, wall: str = WALL_DENSITY, roundoff_of=None, carry_of=None):
    """One steady run; roundoff_of (a run): that run repeated with Omega x (1 + eps) and its step count;
    carry_of (a run): that run repeated for budget.CARRY_FACTOR x its step count."""
    every = int(20 * n * n)  # ~2 decay times L^2 / (4 pi^2 nu) of the slowest box mode, in steps
    nx = int(round(8 * n))
    assert nx == 8 * n and nx % 2 == 0, n  # the disk centre on a cell centre of the lattice
    settings = {"domain.nx": nx, "coupling.bounce_back": scheme, "run.check_every": every,
                "output.monitor_every": every, "coupling.wall_density": wall,
                "run.steady_quantity": "torque", "run.steady_tol": TORQUE_TOL}
    unsets, tag = (), ""
    if roundoff_of is not None:
        sc = runner.read_scene(SCENE)
        settings, unsets = budget.fixed_step_settings(roundoff_of, sc, settings)
        settings["particles.0.omega"] = sc["particles"][0]["omega"] * (1.0 + budget.ROUNDOFF_PERTURBATION)
        tag = "_roundoff"
    elif carry_of is not None:
        settings, unsets = budget.carried_settings(carry_of, runner.read_scene(SCENE), settings)
        tag = "_carried"
    run = runner.run_scene(case.lbde, SCENE, case.work / f"{scheme}_{wall}" / f"N{n}{tag}", settings,
                           threads=case.threads or 1, load_fields=False, timeout_s=None, unsets=unsets)
    a = runner.read_csv(run.out / "hydro_forces.csv")
    return run, abs(float(a["torque"][-1])), float(np.hypot(a["fx"][-1], a["fy"][-1]))


def run_sequence(case, scheme: str, ns: list, wall: str = WALL_DENSITY, roundoff_of=None, carry_of=None):
    """Steady torque |T| and net force |F| for each R/h; the runs. The runs are independent:
    LBDE_CASE_JOBS of them at a time (verification/run_all.py sets it for this long case), the
    largest first. roundoff_of: the runs to repeat with a perturbed Omega (run_one); carry_of: the
    runs to carry on to budget.CARRY_FACTOR x their steps."""
    jobs = max(1, int(os.environ.get("LBDE_CASE_JOBS", "1")))
    of = dict(zip(ns, roundoff_of)) if roundoff_of is not None else {}
    co = dict(zip(ns, carry_of)) if carry_of is not None else {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {n: pool.submit(run_one, case, scheme, n, wall, of.get(n), co.get(n))
                   for n in sorted(ns, reverse=True)}
        done = [futures[n].result() for n in ns]
    return [d[0] for d in done], np.asarray([d[1] for d in done]), np.asarray([d[2] for d in done])


def iteration_error(run) -> float:
    """Estimated iteration error of a run's final torque, relative (summary.json steady_check,
    sim/steady_monitor.hpp): the transient left plus the period-2 mode, plus the drift per check
    times the checks of the run (how far a torque that never settles moved over the run)."""
    e = run.summary["steady_check"]["iteration_error"]
    drift = (e.get("drift") or 0.0) * e["checks"]
    return budget.steady_iteration_error(run.summary) + drift


def mass_change(run) -> float:
    mass = runner.read_csv(run.out / "timeseries.csv")["mass"]  # fluid mass of the periodic box
    return float(mass[-1] / mass[0] - 1.0)


def body(case):
    sc = runner.read_scene(SCENE)
    p = sc["particles"][0]
    R, omega = p["radius"], p["omega"]
    nu, rho = sc["fluid"]["nu"], sc["fluid"]["rho0"]
    thick = sc["coupling"]["thickness"]
    t_ref = 4.0 * math.pi * rho * nu * omega * R**2 * thick  # unbounded cylinder, Batchelor (1967) 4.5
    ns_b = RESOLUTIONS[case.mode]
    octaves = [octave_resolutions(k, case.mode) for k in range(OCTAVES[case.mode])]
    ns_s = [n for octave in octaves for n in octave]
    seq = {"bouzidi": (ns_b, *run_sequence(case, "bouzidi", ns_b)),
           "simple": (ns_s, *run_sequence(case, "simple", ns_s))}
    # round-off: the Bouzidi runs again with Omega x (1 + eps), the same steps; the paper's local density
    ns_x = [n for n in ns_b if n <= EXTRA_MAX_N]
    _, t_ro, _ = run_sequence(case, "bouzidi", ns_x, roundoff_of=seq["bouzidi"][1][:len(ns_x)])
    local = {"bouzidi": (ns_x, *run_sequence(case, "bouzidi", ns_x, wall="local")),
             "simple": (octaves[0], *run_sequence(case, "simple", octaves[0], wall="local"))}
    # the measured iteration error: runs carried on to CARRY_FACTOR x their steps
    ns_c = {"bouzidi": [n for n in ns_b if n <= CARRY_MAX_N], "simple": octaves[0]}
    carried = {}
    for scheme, ns in ns_c.items():
        by_n = dict(zip(seq[scheme][0], zip(seq[scheme][1], seq[scheme][2])))
        _, t_c, _ = run_sequence(case, scheme, ns, carry_of=[by_n[n][0] for n in ns])
        carried[scheme] = {n: abs(tc / by_n[n][1] - 1.0) for n, tc in zip(ns, t_c)}

    # Bouzidi: pair-wise orders and the Richardson extrapolant of the three finest resolutions.
    _, runs_b, t_b, _ = seq["bouzidi"]
    f3 = t_b[-3:]
    p_b = math.log2(abs(f3[0] - f3[1]) / abs(f3[1] - f3[2]))   # finest three, ratio 2
    t_inf = f3[2] + (f3[2] - f3[1]) / (2.0**p_b - 1.0)        # Richardson extrapolant
    pair_b = [None, None] + [math.log2(abs(t_b[k - 1] - t_b[k - 2]) / abs(t_b[k] - t_b[k - 1]))
                             for k in range(2, len(t_b))]
    # Simple bounce-back: deviation from the Bouzidi extrapolant, RMS per octave, order between octaves.
    _, runs_s, t_s, _ = seq["simple"]
    err_s = np.abs(t_s / t_inf - 1.0)
    per_octave = np.split(err_s, len(octaves))
    rms = [float(np.sqrt(np.mean(e**2))) for e in per_octave]
    env = [float(np.max(e)) for e in per_octave]
    oct_orders = [math.log2(rms[k] / rms[k + 1]) for k in range(len(rms) - 1)]
    p_s = oct_orders[-1]

    variants, thr, max_force = [], [], 0.0
    for scheme, (ns, runs, t, force) in seq.items():
        errors = [abs(v - t_inf) / t_inf for v in t]
        rel_force = [fo / (tv / R) for fo, tv in zip(force, t)]
        max_force = max(max_force, max(rel_force))
        extras = []
        for i, (tv, rf, r) in enumerate(zip(t, rel_force, runs)):
            x = {"torque_Nm": float(tv), "T / T_unbounded": float(tv / t_ref)}
            if scheme == "bouzidi":
                x["order_of_changes"] = pair_b[i]
            else:
                x["octave"] = i // len(OCTAVE_STEPS[case.mode])
            e = r.summary["steady_check"]["iteration_error"]
            x.update({"|F| R / |T|": rf, "steps_to_steady": int(r.summary["steps"]),
                      "fluid mass change over the run": mass_change(r),
                      "iteration_error": iteration_error(r), "torque drift per check": e.get("drift")})
            extras.append(x)
        rows = report.make_rows(ns, errors, runs, extras, with_orders=False)
        variants.append({"name": f"{LABELS[scheme]} (error: against the Bouzidi extrapolant)", "rows": rows})
    m = len(OCTAVE_STEPS[case.mode])
    octave_runs = [runs_s[k * m:(k + 1) * m] for k in range(len(octaves))]
    octave_rows = [report.make_row(octaves[k][0], rms[k], oct_orders[k - 1] if k else None,
                                   **{"R/h range": f"{octaves[k][0]}..{octaves[k][-1]}",
                                      "max_error (envelope)": env[k],
                                      "steps": sum(int(r.summary["steps"]) for r in octave_runs[k]),
                                      "wall_time_s": sum(r.summary["wall_time_s"] for r in octave_runs[k]),
                                      "mlups": None})
                   for k in range(len(octaves))]
    variants.append({"name": "simple bounce-back: RMS error per octave (error: RMS over the octave's "
                     "resolutions; N: the octave's first R/h)", "rows": octave_rows})
    thr.append(th.at_least(f"{LABELS['bouzidi']}: observed order of the torque, R/h = {ns_b[-3]}..{ns_b[-1]}",
                           p_b, ORDER_MIN))
    thr.append(th.at_least(f"{LABELS['simple']}: observed order of the octave RMS error, R/h = "
                           f"{octaves[-2][0]}..{octaves[-2][-1]} to {octaves[-1][0]}..{octaves[-1][-1]}",
                           p_s, ORDER_MIN))
    thr.append(th.at_most("max over runs of |F| / (|T| / R) (zero by symmetry)", max_force, FORCE_LIMIT))

    # ---- error budget of the torques (harness/budget.py) ----
    gci_b = budget.gci(f3[2], f3[1], 2.0, p_b)  # Roache's fine-grid GCI, three grids, Fs = 1.25
    bud = budget.Budget()
    for k, (n, r, tv) in enumerate(zip(ns_b, runs_b, t_b)):
        finest = k == len(ns_b) - 1
        bud.add(f"{LABELS['bouzidi']}: torque", n, float(tv), gci_b if finest else abs(tv / t_inf - 1.0),
                "GCI of the three finest (Fs = 1.25)" if finest else "Richardson extrapolant",
                iteration_error(r), abs(t_ro[k] / tv - 1.0) if k < len(t_ro) else None,
                measured=carried["bouzidi"].get(n))
    for n, r, tv in zip(ns_s, runs_s, t_s):
        bud.add(f"{LABELS['simple']}: torque", n, float(tv), abs(tv / t_inf - 1.0), "Bouzidi extrapolant",
                iteration_error(r), measured=carried["simple"].get(n))
    for k in range(len(octaves)):
        bud.add(f"{LABELS['simple']}: octave RMS error", octaves[k][0], rms[k], rms[k], "Bouzidi extrapolant",
                max(iteration_error(r) for r in octave_runs[k]))  # an RMS moves by at most the largest change
    thr += [bud.threshold(), bud.roundoff_threshold(), bud.measured_threshold(), bud.estimate_threshold()]
    variants.append(bud.variant(perturbation=f"{budget.ROUNDOFF_PERTURBATION:g} (Omega, Bouzidi runs)"))

    # ---- the moving-wall term's density: rho0 (the sequences) against the paper's local density ----
    mass_rho0_simple = max(abs(mass_change(r)) for r in runs_s)
    thr.append(th.at_most("rho0 form, simple bounce-back: max over runs of |fluid mass change| (closed box)",
                          mass_rho0_simple, MASS_LIMIT_RHO0_SIMPLE))
    cmp_rows = []
    for scheme, (ns, runs_l, t_l, _) in local.items():
        base = dict(zip(seq[scheme][0], zip(seq[scheme][1], seq[scheme][2])))
        for n, rl, tl in zip(ns, runs_l, t_l):
            r0, t0 = base[n]
            el = rl.summary["steady_check"]["iteration_error"]
            cmp_rows.append(report.make_row(n, abs(tl / t_inf - 1.0), None, rl, **{
                "scheme": scheme, "torque local / torque rho0 - 1": float(tl / t0 - 1.0),
                "mass change, local": mass_change(rl), "mass change, rho0": mass_change(r0),
                "torque drift per check, local": el.get("drift"),
                "torque drift per check, rho0": r0.summary["steady_check"]["iteration_error"].get("drift"),
                "iteration_error, local (drift x checks included)": iteration_error(rl)}))
    variants.append({"name": "The paper's moving-wall term (local density, paper eq. 6) against rho0 (error: "
                             "|T_local / T_inf - 1|, T_inf the rho0 Bouzidi extrapolant)", "rows": cmp_rows})
    fig, ax = figures._new("Torque error against resolution")
    e_b = np.abs(t_b / t_inf - 1.0)
    ax.loglog(ns_b[:-1], np.maximum(e_b[:-1], 1e-16), "o-", mfc="none", label=LABELS["bouzidi"])
    ax.loglog(ns_s, err_s, "s", ms=4, mfc="none", color="C1", label=f"{LABELS['simple']}, each R/h")
    mid = [math.sqrt(o[0] * o[-1]) for o in octaves]
    ax.loglog(mid, rms, "D-", color="C1", label=f"{LABELS['simple']}, octave RMS (order {p_s:.2f})")
    ax.loglog(mid, rms[0] * (np.asarray(mid) / mid[0]) ** -1.0, "k:", lw=1, label="slope -1 guide")
    ax.set_xlabel("R / h (lattice nodes per radius) [-]")
    ax.set_ylabel("|T_N / T_inf - 1| [-]")
    ax.legend(fontsize=7)
    case.add_figure("convergence.png", fig,
                    "Deviation of the steady torque from the Bouzidi "
                 "sequence's Richardson extrapolant T_inf (log-log). Bouzidi converges smoothly (its finest "
                 "point is omitted: it is close to T_inf by construction); simple bounce-back scatters "
                 "with the staircase, and its octave RMS falls at first order (slope -1 guide).")
    fig, ax = figures._new("Torque against resolution")
    for k, scheme in enumerate(seq):
        ns, _, t, _ = seq[scheme]
        ax.plot(ns, t / t_ref, figures.MARKERS[k] + "-", mfc="none", label=LABELS[scheme])
    ax.axhline(t_inf / t_ref, ls=":", color="C0", label="Richardson limit of the Bouzidi sequence")
    ax.axhline(1.0, color="k", lw=1, label="unbounded fluid 4 pi mu Omega R^2")
    ax.set_xscale("log")
    ax.set_xlabel("R / h (lattice nodes per radius) [-]")
    ax.set_ylabel("|T| / (4 pi mu Omega R^2) [-]")
    ax.legend(fontsize=7)
    case.add_figure("torque.png", fig,
                    "Steady torque over the unbounded-fluid value against R/h, "
                 "with the extrapolated limit; the periodic box raises the torque by ~5 %.")
    work = [{"label": LABELS[s], "wall": [r.summary["wall_time_s"] for r in seq[s][1]],
             "error": list(np.maximum(np.abs(seq[s][2] / t_inf - 1.0), 1e-16))} for s in seq]
    case.add_figure("work_precision.png", figures.work_precision_figure(
        work, ylabel="|T - T_inf| / T_inf [-]", title="Work-precision of the torque"),
                    "Deviation from the Bouzidi extrapolant against the "
                 "wall time to steady state (single thread). The finest Bouzidi point is close to T_inf by "
                 "construction.")

    params = {"R": f"{R:g} m", "L = 8 R (periodic box)": f"{sc['domain']['lx']:g} m", "Omega": f"{omega:g} rad/s",
              "nu": f"{nu:g} m^2/s", "rho": f"{rho:g} kg/m^3", "Re = Omega R^2 / nu": omega * R**2 / nu,
              "4 pi mu Omega R^2": f"{t_ref:.6e} N m (per {thick:g} m depth)",
              "lambda": sc["collision"]["lambda"], "resolutions R/h, Bouzidi": str(ns_b),
              "resolutions R/h, simple (octaves)": "; ".join(str(o) for o in octaves),
              "steady state": f"run.steady_quantity = torque, steady_tol = {TORQUE_TOL:g} (estimated iteration "
                              "error of the final torque, relative)",
              "coupling.wall_density (the sequences)": WALL_DENSITY,
              "Richardson extrapolant (Bouzidi)": f"{t_inf:.6e} N m",
              "T_inf / (4 pi mu Omega R^2)": t_inf / t_ref}
    notes = [
        "Simple bounce-back's torque is not a monotone sequence: each R/h gives the disk another staircase "
        f"and another effective radius; its error stays below {max(env):.2%} and its octave envelope "
        "(max) is listed beside the RMS. The pair-wise order of three resolutions of such a sequence is "
        "not an order of convergence (it can be negative while the error falls), hence the octaves.",
        "The force is zero to round-off: the solid map, the link set and the surface velocities are "
        "quarter-turn symmetric about the box centre; only the summation order breaks the symmetry.",
        "The moving-wall term -2 alpha V_b.e_k of each link (paper eq. 6) takes alpha = 3 w_k rho with the "
        "density of the link's fluid node in the paper and by default (coupling.wall_density = local). In "
        "this closed box that form changes the fluid mass at a steady rate (table 'The paper's moving-wall "
        "term'): the density is not mirror-symmetric about the rotating disk while V_b.e_k is antisymmetric, "
        "so the terms of opposite links do not cancel, and the torque (proportional to mu = rho nu) follows "
        "the mass: it drifts by the column 'torque drift per check, local' every check and has no steady "
        "value (simple bounce-back R/h = 6 carried on to 2e6 steps: mass and torque both +10.8 %). With "
        "rho0 (Ladd 1994's incompressible form) the terms of the mirror-symmetric link set cancel exactly "
        "and simple bounce-back keeps the mass to round-off (threshold); Bouzidi's interpolation exchanges "
        "a little mass with either form, but with rho0 the torque barely follows it (drift ~1e-8 .. 1e-10 "
        "per check against ~1e-4 with the local density). The sequences therefore use rho0, which has a "
        "steady torque whose iteration error can be bounded; the paper's form stays the solver's default, "
        "since the paper fixes it (alpha with the local density, after its eq. 6) and in open flows (the "
        "HET scenes, with Zou-He sides that hold the density) the mass it exchanges leaves the domain.",
        "Steady state: every run stops on its torque (run.steady_quantity = torque): the solver "
        "extrapolates the remaining change of the 1-2-1 filtered torque from the geometric rate of its "
        "second differences, adds the period-2 amplitude and reports apart a constant drift (SCENE_KEYS.md); "
        "the iteration error of the error budget is that estimate plus the drift times the checks of the run. "
        "Round-off floor: the Bouzidi runs repeated with Omega x (1 + 1e-14) and the same step count.",
        f"Measured iteration error: the Bouzidi runs R/h <= {CARRY_MAX_N} and the first simple octave carried on "
        f"to {budget.CARRY_FACTOR} x their steps (fixed step count); the torque's change over the extra steps "
        "is the iteration error the stop left, a drift included (columns 'iteration measured', "
        "'measured / allowance' and 'estimate / measured' of the error budget).",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
