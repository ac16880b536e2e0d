#!/usr/bin/python3
"""DEM normal modes of bonded packings: the exact critical step against the engine's, and leapfrog dispersion.

What is computed
    lbde_dem_modes (dem_modes/*.cpp, Eigen) builds a packing with the DE engine (dem::Engine: disks,
    bond_touching with stress-free bonds, unbreakable here), reads its bonds (Engine::contacts) and
    assembles the stiffness K of the linearised contact law of the paper (section 2.1): per bond a
    normal spring kn = (kn/d) d on (u_j - u_i).n and a shear spring ks = (ks/kn) kn on
    u_s = (u_j - u_i).t - r_i theta_i - r_j theta_j; M = diag(m, m, I) from the engine. It solves
    K phi = omega^2 M phi (Eigen's GeneralizedSelfAdjointEigenSolver).

Checks (SI units; thresholds are the named constants below)
    (a) Known spectra: a bonded pair, omega_n^2 = 2 kn / m and omega_s^2 = ks (2/m + 2 r^2/I); a chain
        of N disks with ks = 0, omega_j = 2 sqrt(kn/m) sin(pi j / (2N)) (free-free spring chain); an
        equilateral triangle with ks = 0, omega^2 = {0 x 6, 3 kn/(2m) x 2, 3 kn/m}: every eigenvalue
        omega^2 within SPECTRUM_LIMIT of omega_max^2 (in omega^2: a zero mode's omega is the square
        root of round-off).
    (b) The exact critical step of the engine's velocity Verlet, dt_exact = 2 / omega_max (undamped;
        e.g. Hairer, Lubich & Wanner, Geometric Numerical Integration, 2006), against the engine's
        estimates (dem/critical_step.cpp): dt_crit (a bound for any packing of these disks) and
        dt_current_contacts (the bonds present) must not exceed it (conservative; by how much is in
        the table), and against the step at which a run of the engine actually grows (bisection on
        dt / dt_exact in [0.9, 1.1], 22 halvings; growth: the displacement of the last eighth of a
        4000-step run over the first above 100): within BLOWUP_LIMIT of dt_exact.
    (d) The HET's own bonded packing: the drilled sample of validation/het (pack.py, run_het.py) for
        HET_SEEDS, bonded as validation/het/scene.toml bonds it (dem.bond_tolerance, stress-free, bonded
        to the walls y = 0 and H), through the same (b) checks; the step the scene allows (dem.safety x
        dt_crit) against the exact one is in the table and the figure.
    (c) Leapfrog dispersion: a bonded pair oscillating along its axis, stepped by the engine at
        dt = f x 2 / omega; its discrete frequency from the exact three-term recurrence of the
        positions, s_{n+1} + s_{n-1} = 2 cos(omega_d dt) s_n (least squares), against
        sin(omega_d dt / 2) = omega dt / 2: within LEAPFROG_LIMIT.
"""
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, budget, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "DEM normal modes of bonded packings: exact critical step against the engine's, leapfrog dispersion"

# --- thresholds, next to the reference they check ----------------------------------------
SPECTRUM_LIMIT = 1e-12   # |omega^2 - omega_analytic^2| / omega_max^2 (round-off of a dense eigensolver)
BLOWUP_LIMIT = 1e-5      # |dt_blowup / dt_exact - 1|: bisection 0.2 / 2^22 and the growth detection
CONSERVATIVE_SLACK = 1e-12  # engine estimate <= dt_exact (1 + this): equal for a single bond
LEAPFROG_LIMIT = 1e-9    # |omega_d / predicted - 1|

PACKINGS = {  # name -> (label, args)
    "gate": [("pair", "bonded pair", {"packing": "pair"}),
             ("chain0", "chain of 8, ks = 0", {"packing": "chain", "n": 8, "ks_over_kn": 0.0}),
             ("triangle0", "triangle, ks = 0", {"packing": "triangle", "ks_over_kn": 0.0}),
             ("chain", "chain of 8, ks/kn = 0.4", {"packing": "chain", "n": 8}),
             ("triangle", "triangle, ks/kn = 0.4", {"packing": "triangle"}),
             ("hex", "hexagonal patch, 19 disks", {"packing": "hex", "n": 2}),
             ("poly", "polydisperse hexagonal patch, 37 disks (r = 0.8..1 mm)", {"packing": "poly", "n": 3})],
}
PACKINGS["full"] = PACKINGS["gate"] + [
    ("hex4", "hexagonal patch, 61 disks", {"packing": "hex", "n": 4}),
    ("poly6", "polydisperse hexagonal patch, 127 disks", {"packing": "poly", "n": 6})]
FRACTIONS = [0.05, 0.3, 0.6, 0.9, 0.99]
# (d) the HET's own bonded packing: the drilled sample of validation/het (pack.py, run_het.py) for these
# seeds, bonded as validation/het/scene.toml bonds it (touching pairs within dem.bond_tolerance, stress-free,
# and to the walls y = 0, H: dem.bond_walls = true)
HET_SEEDS = {"gate": [2011], "full": [2011, 2012, 2013]}
HET_BOX = (0.03, 0.01)       # l, H [m] (validation/het/workflow/config: geometry)
HET_SCENE = HERE.parents[1] / "validation" / "het" / "scene.toml"

BASELINE = bl.Policy(path=HERE / "baseline.json", rows=False,
                     why="Thresholds only: every figure is checked against its reference.")
REFERENCE = {
    "description": "Normal-mode frequencies of the linearised contact law of bonded packings (Eigen) against "
                   "analytic spectra, the exact critical step 2/omega_max against the engine's estimate and its "
                   "runs, and the leapfrog discrete frequency of a two-disk oscillation.",
    "source": "Paper section 2.1 (contact law); Cundall & Strack, Geotechnique 29, 47 (1979); Hairer, Lubich & "
              "Wanner, Geometric Numerical Integration (2006) (Stoermer-Verlet stability and dispersion)",
}
CASE = Case("dem_modes", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def tool_path(lbde: Path) -> Path:
    return runner.tool_path(lbde, "lbde_dem_modes", "LBDE_DEM_MODES")


def run(exe, cmd, **kw):
    argv = [str(exe), cmd]
    for k, v in kw.items():
        argv += [f"--{k.replace('_', '-')}", ",".join(map(repr, v)) if isinstance(v, list) else str(v)]
    t0 = time.perf_counter()
    proc = subprocess.run(argv, capture_output=True, text=True, timeout=3600)
    if proc.returncode != 0:
        raise RuntimeError(f"lbde_dem_modes failed ({proc.returncode}): {' '.join(argv)}\n{proc.stderr}")
    out = json.loads(proc.stdout)
    out["wall_s"] = time.perf_counter() - t0
    return out


def analytic(key, d):
    """Analytic spectrum (sorted) of the packings that have one, else None."""
    m, kn_d, r, I = d["mass0"], d["kn_over_d"], d["radius"], d["inertia0"]
    kn = kn_d * 2 * r
    ks = d["ks_over_kn"] * kn
    if key == "pair":  # rigid: 3 translations/rotation; normal 2 kn/m; shear ks (2/m + 2 r^2/I); one more zero
        return sorted([0.0, 0.0, 0.0, 0.0, math.sqrt(2 * kn / m), math.sqrt(ks * (2 / m + 2 * r * r / I))])
    if key == "chain0":  # free-free chain along x: omega_j = 2 sqrt(kn/m) sin(pi j / (2N)); y, theta free
        n = d["disks"]
        return sorted([2 * math.sqrt(kn / m) * math.sin(math.pi * j / (2 * n)) for j in range(n)] + [0.0] * (2 * n))
    if key == "triangle0":  # equilateral spring triangle: 3 kn/(2m) (x2), 3 kn/m; rigid 3 + free rotations 3
        return sorted([0.0] * 6 + [math.sqrt(1.5 * kn / m)] * 2 + [math.sqrt(3 * kn / m)])
    return None


def het_scene_dem() -> dict:
    """The [dem] keys of the HET scene that set its bonded packing's stiffness and bonds."""
    import tomllib
    d = tomllib.loads(HET_SCENE.read_text())["dem"]
    if not (d.get("bond_at_start") and d.get("bond_walls") and d.get("bond_gap") == "stress_free"):
        raise RuntimeError(f"{HET_SCENE}: the (d) check assumes bond_at_start, bond_walls and bond_gap = stress_free")
    return d


def het_packings(case, exe, thr) -> list:
    """(d): each seed's drilled HET sample through the tool (modes, engine estimates, bisection)."""
    sys.path.insert(0, str(HET_SCENE.parent))
    import run_het  # noqa: E402  (validation/het: the sample the HET campaign runs)
    dem = het_scene_dem()
    rows = []
    for seed in HET_SEEDS[case.mode]:
        sample = run_het.prepare_sample(case.lbde, case.work / f"het_s{seed}", *HET_BOX, seed=seed)
        d = run(exe, "modes", packing="csv", csv=case.work / f"het_s{seed}" / "particles.csv",
                walls=[0.0, HET_BOX[1]], tolerance=dem["bond_tolerance"], density=dem["density"],
                kn_over_d=dem["kn_over_d"], ks_over_kn=dem["ks_over_kn"])
        w = np.array(d["omega"])
        label = f"HET sample, seed {seed}, {d['disks']} disks"
        blow = d["blowup_dt"] / d["dt_exact"] - 1 if d["blowup_found"] else float("nan")
        thr.append(th.at_most(f"(d) {label}: |dt at which the engine's run grows / (2/omega_max) - 1|", abs(blow),
                              BLOWUP_LIMIT))
        thr.append(th.at_most(f"(d) {label}: engine dt_crit / exact 2/omega_max (conservative)",
                              d["engine_dt_crit"] / d["dt_exact"], 1 + CONSERVATIVE_SLACK))
        thr.append(th.at_most(f"(d) {label}: engine dt with the present bonds / exact (conservative)",
                              d["engine_dt_current_contacts"] / d["dt_exact"], 1 + CONSERVATIVE_SLACK))
        zero = int(np.count_nonzero(w < 1e-6 * d["omega_max"]))
        rows.append(report.make_row(d["disks"], abs(blow), None, None, packing=label, bonds=d["bonds"],
                                    wall_bonds=d["wall_bonds"], zero_modes=zero, omega_max=d["omega_max"],
                                    dt_exact=d["dt_exact"], engine_dt_crit=d["engine_dt_crit"],
                                    crit_over_exact=d["engine_dt_crit"] / d["dt_exact"],
                                    current_over_exact=d["engine_dt_current_contacts"] / d["dt_exact"],
                                    # the scene's own dem.safety if it sets one, else the engine's default (the key's)
                                    allowed_over_exact=(float(dem["safety"]) * d["engine_dt_crit"] if "safety" in dem
                                                        else d["engine_dt_allowed"]) / d["dt_exact"],
                                    blowup_over_exact=d["blowup_dt"] / d["dt_exact"], spectrum_err=None,
                                    packing_fraction=sample["packing"].get("packing_fraction"),
                                    wall_time_tool_s=d["wall_s"]))
    return rows


def body(case):
    exe = tool_path(case.lbde)
    thr, variants = [], []
    rows, spectra = [], {}
    for key, label, args in PACKINGS[case.mode]:
        d = run(exe, "modes", **args)
        w = np.array(d["omega"])
        spectra[label] = w / d["omega_max"]
        ref = analytic(key, d)
        spec_err = None
        if ref is not None:
            # in omega^2, the eigenvalue itself: a zero mode's omega is the square root of round-off
            spec_err = float(np.max(np.abs(np.sort(w) ** 2 - np.array(ref) ** 2)) / d["omega_max"] ** 2)
            thr.append(th.at_most(f"(a) {label}: max |omega^2 - omega_analytic^2| / omega_max^2", spec_err, SPECTRUM_LIMIT))
        blow = d["blowup_dt"] / d["dt_exact"] - 1 if d["blowup_found"] else float("nan")
        thr.append(th.at_most(f"(b) {label}: |dt at which the engine's run grows / (2/omega_max) - 1|", abs(blow), BLOWUP_LIMIT))
        thr.append(th.at_most(f"(b) {label}: engine dt_crit / exact 2/omega_max (conservative)",
                              d["engine_dt_crit"] / d["dt_exact"], 1 + CONSERVATIVE_SLACK))
        thr.append(th.at_most(f"(b) {label}: engine dt with the present bonds / exact (conservative)",
                              d["engine_dt_current_contacts"] / d["dt_exact"], 1 + CONSERVATIVE_SLACK))
        rows.append(report.make_row(d["disks"], abs(blow), None, None, packing=label, bonds=d["bonds"],
                                    omega_max=d["omega_max"], dt_exact=d["dt_exact"], engine_dt_crit=d["engine_dt_crit"],
                                    crit_over_exact=d["engine_dt_crit"] / d["dt_exact"],
                                    current_over_exact=d["engine_dt_current_contacts"] / d["dt_exact"],
                                    blowup_over_exact=d["blowup_dt"] / d["dt_exact"],
                                    spectrum_err=spec_err, wall_time_tool_s=d["wall_s"]))
    het_rows = het_packings(case, exe, thr)
    if het_rows:
        variants.append({"name": "(d) the HET's drilled sample, bonded as validation/het/scene.toml (N: disks; error: "
                                 "|dt_blowup / dt_exact - 1|)", "rows": het_rows})
    rows_all = rows + het_rows
    variants.append({"name": "(a, b) bonded packings, kn/d = 150e6 N/m^2, r = 1 mm, rho = 2650 kg/m^3 "
                             "(N: disks; error: |dt_blowup / dt_exact - 1|)", "rows": rows})
    lf = run(exe, "leapfrog", fractions=FRACTIONS)
    lrows = []
    for r in lf["rows"]:
        thr.append(th.at_most(f"(c) pair, dt = {r['fraction_of_critical']:g} x 2/omega: |omega_d / predicted - 1|",
                              r["rel_dev"], LEAPFROG_LIMIT))
        lrows.append(report.make_row(r["fraction_of_critical"], r["rel_dev"], None, None, dt=r["dt"],
                                     omega_d_measured=r["omega_d_measured"], omega_d_predicted=r["omega_d_predicted"],
                                     omega_d_over_omega=r["omega_d_over_omega"]))
    variants.append({"name": f"(c) two-disk normal oscillation, omega = {lf['omega']:.6g} rad/s, {lf['steps']} steps "
                             "(N: dt / (2/omega); error: |omega_d / predicted - 1|)", "rows": lrows})

    # error budget (harness/budget.py; issue 30): no time stepping to a steady state in (a)-(c). (a) and (c) are
    # exact in exact arithmetic (the figure is round-off): beside the double floor, n_dof eps for a backward
    # stable symmetric eigensolver (Golub & Van Loan, Matrix Computations, 4th ed. (2013), sec. 8.3) and eps for
    # the recurrence fit; (b) is limited by the bisection's resolution 0.2 / 2^22 (its discretization).
    bud = budget.Budget()
    for r in rows:
        if r["spectrum_err"] is not None:
            bud.add(f"(a) {r['packing']}: max |omega^2 - omega_analytic^2| / omega_max^2", r["N"], r["spectrum_err"], 0.0,
                    "exact: analytic spectrum (the figure is round-off)", "n/a: direct eigensolver",
                    double_floor=3 * r["N"] * budget.DOUBLE_EPS)
        bud.add(f"(b) {r['packing']}: |dt_blowup / dt_exact - 1|", r["N"], r["error"], 0.2 / 2**22,
                "bisection resolution 0.2 / 2^22", "n/a: bisection of fixed-step runs")
    for r in het_rows:
        bud.add(f"(d) {r['packing']}: |dt_blowup / dt_exact - 1|", r["N"], r["error"], 0.2 / 2**22,
                "bisection resolution 0.2 / 2^22", "n/a: bisection of fixed-step runs")
    for r in lf["rows"]:
        bud.add(f"(c) pair, dt = {r['fraction_of_critical']:g} x 2/omega: |omega_d / predicted - 1|", None, r["rel_dev"],
                0.0, "exact: three-term recurrence (the figure is round-off)", None, double_floor=budget.DOUBLE_EPS)
    variants.append(bud.variant(roundoff="not measured (the tool's runs have no perturbed-input switch); double floor: "
                                         "3 n_disks eps (a), eps (c: its figure / eps is the least-squares fit's "
                                         "amplification of round-off on the sampled positions)"))
    fig, ax = figures._new("(a) Normal-mode spectra, omega / omega_max")
    for k, (label, s) in enumerate(spectra.items()):
        ax.plot(np.arange(len(s)) / max(len(s) - 1, 1), np.sort(s), figures.MARKERS[k % 10] + "-", ms=3, lw=0.7,
                mfc="none", label=label)
    figures.label_axes(ax, "mode index / (3 n - 1) [-]", "omega / omega_max [-]", ax.get_title(), legend_size=7)
    case.add_figure("spectra.png", fig, "(a) Sorted normal-mode frequencies of each bonded packing, scaled by its "
                    "highest one (which sets the exact critical step 2/omega_max).")
    fig, ax = figures._new("(b) The engine's critical-step estimates against the exact 2/omega_max")
    xs = np.arange(len(rows_all))
    ax.bar(xs - 0.2, [r["crit_over_exact"] for r in rows_all], 0.4, label="dt_crit (any packing of these disks)")
    ax.bar(xs + 0.2, [r["current_over_exact"] for r in rows_all], 0.4, label="dt with the present bonds")
    ax.plot(xs, [r["blowup_over_exact"] for r in rows_all], "k^", label="run grows (bisection)")
    allowed = [r.get("allowed_over_exact") for r in rows_all]
    if any(a is not None for a in allowed):
        ax.plot(xs, [np.nan if a is None else a for a in allowed], "rs", mfc="none", label="HET: the step allowed (safety x dt_crit)")
    ax.axhline(1.0, color="0.3", lw=0.8)
    ax.set_xticks(xs)
    ax.set_xticklabels([r["packing"].split(",")[0][:18] for r in rows_all], rotation=30, ha="right", fontsize=7)
    figures.label_axes(ax, "packing", "dt / (2 / omega_max) [-]", ax.get_title())
    case.add_figure("critical_step.png", fig, "(b) The engine's estimates of the critical step as fractions of the "
                    "exact one (below 1: conservative), and the step at which the engine's own run starts to grow.")
    fig, ax = figures._new("(c) Leapfrog discrete frequency of the two-disk oscillation")
    x = np.linspace(0.0, 1.0, 200)
    ax.plot(x, np.where(x > 0, np.arcsin(np.clip(x, 0, 1)) / np.maximum(x, 1e-12), 1.0), "-", color="0.3",
            label="asin(omega dt/2) / (omega dt/2)")
    ax.plot([r["fraction_of_critical"] for r in lf["rows"]], [r["omega_d_over_omega"] for r in lf["rows"]], "o",
            mfc="none", label="engine run (least squares on the recurrence)")
    figures.label_axes(ax, "omega dt / 2 [-]", "omega_d / omega [-]", ax.get_title())
    case.add_figure("leapfrog.png", fig, "(c) Discrete angular frequency of the engine's velocity Verlet on a bonded "
                    "pair against sin(omega_d dt/2) = omega dt/2; dt up to 0.99 of the critical step.")
    fig = figures.work_precision_figure(
        [{"label": "Eigen generalized eigensolver + bisection, per packing", "wall": [r["wall_time_tool_s"] for r in rows_all],
          "error": [max(r["error"], 1e-12) for r in rows_all]}],
        ylabel="|dt_blowup / dt_exact - 1| [-]")
    case.add_figure("work_precision.png", fig, "Work-precision: the tool's wall time per packing (modes and the "
                    "bisection of 22 engine runs of 4000 steps) against the agreement of run and prediction.")
    params = {"kn/d": "150e6 N/m^2", "ks/kn": "0.4 (0 for the analytic chain and triangle)", "radius": "1 mm",
              "density": "2650 kg/m^3", "mass convention": "disk, thickness 1 m (engine default)",
              "bonds": "stress-free, Cn/d = -1e12, Cs/d = 1e12 N/m (never break)", "damping": "none"}
    notes = [
        "The engine's dt_crit bounds any packing of the present disks (each with its most possible neighbours, a "
        "Gershgorin bound): it is 0.41 to 0.77 of the exact step here. With the present bonds the bound is exact for "
        "a single bond (the pair: ratio 1) and 0.77 to 0.98 of the exact step otherwise.",
        "(d) The HET's own drilled sample (validation/het pack.py and run_het.py, the scene's bonding): its zero "
        "modes are the disks and clusters left without a bond path to a wall (rattlers) and the rolling mode of a "
        "disk held by one bond; the highest mode sets the exact critical step, against which the scene's allowed "
        "DE step (dem.safety x dt_crit) is stated.",
        "Not covered: damping (dashpots, local damping: the engine's damped factor is not checked here).",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
