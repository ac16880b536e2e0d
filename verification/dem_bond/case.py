#!/usr/bin/python3
"""Cohesive bond of the paper's contact law: tensile and shear failure, no re-bonding.

Physics (F. Lominé, L. Sibille, D. Marot, 'A coupled discrete element - lattice Boltzmann method to
    investigate internal erosion in soil', ComGeo II, Cavtat-Dubrovnik, 2011: section 2.1, Fig. 1)
    A bonded contact carries Fn = kn delta (compression positive, tension allowed) and an
    elastic-plastic shear force dFs = -ks dus. It fails in tension when Fn < Cn (Cn < 0) and in
    shear when |Fs| > Fn tan(Phi) + Cs; after a failure the contact is purely frictional
    (Cn = Cs = 0): no tension, |Fs| <= Fn tan(Phi), lost when the disks separate. Bonds are made
    only at the start (dem.bond_at_start) for pairs in contact or within dem.bond_tolerance.
    kn = (kn/d) d, ks = (ks/kn) kn, Cn = (Cn/d) d, Cs = (Cs/d) d with d = r_i + r_j.
    Paper parameters (section 2.4): kn/d = 150e6 N/m^2, ks/kn = 0.4, Phi = 20 deg,
    Cs/d = -Cn/d = 0.25, 1.01, 2.53 N/m; r = 2.53e-4 m.

Tests and measurements (scenes bond_*.toml)
    T  bond_tension.toml: disk 0 fixed, disk 1 pulled away at an imposed speed chosen so that Fn
       drops by about LOAD_INCREMENT |Cn| per step, starting in compression (Fn = |Cn|/2). In T and
       S the load reaches the strength CROSSING_PHASE of a step after a whole step, so that no
       failure depends on how a rounding falls at an exact tie. The failure
       step k_b is the first with bonds = 0 (timeseries.csv; bond_breaks.csv must log the same step
       and mode). A second run stopped at k_b - 1 gives
       the bond force on the fixed disk from particles_final.csv (fx, fy: contact reaction), a
       third stopped at k_b the force just after the failure; the trial force at k_b is
       kn delta(k_b) with delta from particles_series.csv.
    S  bond_shear.toml: disk 0 fixed, disk 1 spins about its fixed centre at an imposed omega, so
       Fs grows by ks r_1 omega dt ~ LOAD_INCREMENT (Fn tan(Phi) + Cs) per step at three normal
       levels: compression (Fn = Cs/tan(Phi), and disk 1 backs away slowly so that the pair is
       pulled apart after the failure), touching (Fn = 0), tension (a gap bonded with
       dem.bond_gap = "paper": Fn = Cn/2). Forces at k_b - 1 and k_b as in T. After the failure the
       shear force at every step follows from the elastic energy of timeseries.csv:
       Fs^2/(2 ks) = dem_elastic - kn delta^2/2 (delta from the positions).
    R  bond_rebond.toml: a free disk bonded to a fixed one is launched away with 1.5 x the bond
       energy at failure Cn^2/(2 kn); it breaks the bond, bounces off a wall, and comes back onto
       the fixed disk with half that energy, which a new bond would capture.
    L  bond_later.toml: pairs touching (A) or within the tolerance (B) at the start are bonded;
       pair C, twice the tolerance apart at the start, collides later with less kinetic energy
       than a bond would hold.

Thresholds (named constants below)
    T, S: the failure is bracketed, F(k_b - 1) within the strength and the trial F(k_b) beyond it
          (exactness of the criterion), |F(k_b - 1)/strength - 1| <= LOAD_INCREMENT (the measured
          failure force is the strength to within the load step), the failure mode is the expected
          one, and the force just after a failure with the disks apart is exactly 0;
    S     after the failure in compression |Fs| / (Fn tan(Phi)) - 1 <= FRICTIONAL_ROUNDOFF at every
          step while delta > 0, and contacts = 0, dem_elastic = 0 once delta < 0 (no tension);
    R, L  bonds never increase (R: 0 after the break; L: 2 at every step), the later contact
          happened (contacts), and the disk rebounds elastically: |v_out / v_in - 1| <=
          REBOUND_LIMIT.
    Error budget (harness/budget.py): the worst T and S failure-force errors (load-step resolution
    against the strength), the R and L rebound errors (time step, against the elastic rebound),
    each with iteration error "n/a: transient" and its round-off floor: the worst test repeated
    with kn/d x (1 + 1e-14) (the same dimensionless test), |figure - figure of that run|, <= 1 % of
    the discretization error; the exact figures (post-failure friction, force after the failure)
    are round-off themselves and stand beside the double-precision floor.
"""
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, budget, dem, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "DEM: cohesive bond, tensile and shear failure, no re-bonding (paper 2.1)"
SCENE_T, SCENE_S = HERE / "bond_tension.toml", HERE / "bond_shear.toml"
SCENE_R, SCENE_L = HERE / "bond_rebond.toml", HERE / "bond_later.toml"
COHESIONS = (0.25, 1.01, 2.53)    # C/d = Cs/d = -Cn/d [N/m], paper 2.4
N_IMPACT = 200                     # R, L: dt = t_c / 200 for the free disk's contacts
CROSSING_PHASE = 0.37              # T, S: the load reaches the strength 0.37 of a step after a whole step

# --- thresholds, next to the reference they check ----------------------------------------
LOAD_INCREMENT = 1e-4       # load step per DE step, relative to the strength: the failure force resolution
FRICTIONAL_ROUNDOFF = 1e-9  # |Fs|/(Fn tan Phi) - 1 after a shear failure (a leftover Cs would be O(1))
REBOUND_LIMIT = 1e-2        # elastic rebound at dt = t_c/200 (dem_impact: error < 1e-6 there); a bond gives <= 0

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",))

REFERENCE = {
    "description": "Cohesive-frictional contact law of the paper: a bonded pair fails in tension when "
                   "Fn < Cn and in shear when |Fs| > Fn tan(Phi) + Cs; afterwards it is purely frictional "
                   "(Cn = Cs = 0); bonds are made only at the start (dem.bond_at_start). Failure forces are "
                   "measured from the outputs at the last bonded step and the failure step under slow, "
                   "imposed loading.",
    "source": "Lominé, Sibille & Marot, ComGeo II 2011 (A coupled discrete element - lattice Boltzmann method to "
              "investigate internal erosion in soil) section 2.1 and Fig. 1 (cohesive-frictional contact law), parameters "
              "section 2.4; Cundall & Strack, Geotechnique 29, 47-65 (1979) for the incremental shear spring",
}
CASE = Case("dem_bond", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)

X0, R0 = 0.004, 2.53e-4   # m, fixed disk 0 of the T, S scenes
RHO = 2650.0


def material(scene):
    d = scene["dem"]
    return d["kn_over_d"], d["ks_over_kn"], math.tan(math.radians(d["friction_deg"]))


def failure_step(run_) -> int:
    """First step with no bond left (timeseries.csv every step)."""
    ts = dem.timeseries(run_)
    gone = np.nonzero(ts["bonds"] < 0.5)[0]
    if gone.size == 0:
        raise runner.SolverError(f"{run_.out}: the bond never failed")
    return int(ts["step"][gone[0]])


def break_log(run_, kb, shear: bool) -> bool:
    """bond_breaks.csv of the run holds exactly one failure, at step k_b, of the expected mode."""
    path = Path(run_.out) / "bond_breaks.csv"
    if not path.is_file():
        return False
    b = runner.read_csv(path)
    return len(b["step"]) == 1 and int(b["step"][0]) == kb and bool(b["shear"][0]) == shear


def forces_at(case, scene, tag, sets, step):
    """Contact force on the fixed disk 0 after `step` steps (particles_final.csv): (Fn, Fs, bonds) with
    force on disk 0 = -Fn n + Fs t, n = +x (towards disk 1), t = +y."""
    r_ = dem.run(case.lbde, scene, case.work / tag / f"to_step_{step}", {**sets, "run.steps": step})
    pf = dem.particles_final(r_)
    return -float(pf["fx"][0]), float(pf["fy"][0]), int(pf["bonds"][0]), float(pf["torque"][0])


def test_tension(case, kn_over_d, c, r1, ro=""):
    d = R0 + r1
    kn, cn = kn_over_d * d, -c * d                  # kn = (kn/d) d, Cn = (Cn/d) d (paper 2.1, 2.4)
    dt = runner.read_scene(SCENE_T)["dem"]["dt"]
    delta_init = 0.5 * abs(cn) / kn                 # start in compression, Fn = |Cn| / 2
    n_cross = round(1.5 / LOAD_INCREMENT) + CROSSING_PHASE  # steps until kn delta = Cn: not a whole number
    v = (kn * delta_init - cn) / (kn * dt * n_cross)  # dFn per step = kn v dt = 1.5 |Cn| / n_cross
    steps = int(n_cross) + 200
    sets = {"dem.cn_over_d": -c, "dem.cs_over_d": c, "particles.1.radius": r1,
            "particles.1.x": X0 + d - delta_init, "particles.1.velocity": [v, 0.0], "run.steps": steps}
    if ro:  # a round-off run (harness/budget.py): kn/d passed to the solver, its own folder
        sets["dem.kn_over_d"] = kn_over_d
    tag = f"T_c{c}_r{r1 / R0:g}{ro}"
    run_ = dem.run(case.lbde, SCENE_T, case.work / tag / "full", sets)
    kb = failure_step(run_)
    ps = dem.particle_series(run_)
    delta = d - (ps["x"][:, 1] - ps["x"][:, 0])    # delta = r_0 + r_1 - |x_1 - x_0|
    fn_before, fs_before, bonds_before, _ = forces_at(case, SCENE_T, tag, sets, kb - 1)
    fn_after, fs_after, bonds_after, _ = forces_at(case, SCENE_T, tag, sets, kb)
    fn_trial = kn * delta[kb]                       # Fn = kn delta, the value the criterion saw at k_b
    fin = run_.summary["dem_final"]
    return {"label": f"C/d = {c} N/m, r_1/r_0 = {r1 / R0:g}", "c": c, "r1": r1, "cn": cn, "kn": kn, "kb": kb,
            "fn_before": fn_before, "fn_trial": fn_trial, "fn_after": fn_after, "fs_after": fs_after,
            "bracket": bool(fn_before >= cn > fn_trial and bonds_before == 1 and bonds_after == 0),
            "rel": abs(fn_before / cn - 1.0), "tensile": fin["bonds_broken_tensile"],
            "shear": fin["bonds_broken_shear"], "logged": break_log(run_, kb, shear=False),
            "delta": delta, "t": ps["time"], "bonds": dem.timeseries(run_)["bonds"], "run": run_,
            "delta_after_m": delta[kb]}


def test_shear(case, kn_over_d, ks_over_kn, mu, c, level, ro=""):
    d = 2.0 * R0
    kn = kn_over_d * d                              # kn = (kn/d) d
    ks = ks_over_kn * kn                            # ks = (ks/kn) kn
    cn, cs = -c * d, c * d                          # Cn, Cs = (C/d) d
    dt = runner.read_scene(SCENE_S)["dem"]["dt"]
    fn0 = {"compression": cs / mu, "touching": 0.0, "tension": 0.5 * cn}[level]
    strength0 = fn0 * mu + cs                       # |Fs| limit Fn tan(Phi) + Cs (paper 2.1)
    n_fail = round(1.0 / LOAD_INCREMENT) + CROSSING_PHASE   # steps until |Fs| = strength: not a whole number
    omega = strength0 / (ks * R0 * dt * n_fail)     # dFs per step = ks r_1 omega dt ~ LOAD_INCREMENT x strength
    # compression: back away so that delta reaches 0 at 1.5 x the nominal failure time
    v_sep = (fn0 / kn) / (1.5 * n_fail * dt) if level == "compression" else 0.0
    steps = int(2.0 * n_fail) + 200
    sets = {"dem.cn_over_d": -c, "dem.cs_over_d": c, "particles.1.x": X0 + d - fn0 / kn,
            "particles.1.omega": omega, "particles.1.velocity": [v_sep, 0.0], "run.steps": steps}
    if ro:  # a round-off run (harness/budget.py): kn/d passed to the solver, its own folder
        sets["dem.kn_over_d"] = kn_over_d
    tag = f"S_c{c}_{level}{ro}"
    run_ = dem.run(case.lbde, SCENE_S, case.work / tag / "full", sets)
    kb = failure_step(run_)
    ps, ts = dem.particle_series(run_), dem.timeseries(run_)
    delta = d - (ps["x"][:, 1] - ps["x"][:, 0])
    fn_b, fs_b, bonds_b, torque_b = forces_at(case, SCENE_S, tag, sets, kb - 1)
    fn_a, fs_a, bonds_a, _ = forces_at(case, SCENE_S, tag, sets, kb)
    strength_b = fn_b * mu + cs                     # at k_b - 1
    fn_trial = kn * delta[kb]                       # Fn = kn delta at k_b (bond_gap "paper": delta0 = 0)
    fs_trial = abs(fs_b) + ks * R0 * omega * dt     # |Fs| + ks |dus|, dus = r_1 omega dt (paper 2.1)
    strength_trial = fn_trial * mu + cs
    # after the failure: |Fs| from the elastic energy, Fs^2/(2 ks) = E_el - kn delta^2 / 2
    e_el = ts["dem_elastic"]
    normal_active = (ts["bonds"] > 0.5) | (delta > 0.0)    # bonded (tension too) or overlapping
    e_normal = np.where(normal_active, 0.5 * kn * delta**2, 0.0)  # kn delta^2 / 2 (bond_gap "paper": delta0 = 0)
    fs_energy = np.sqrt(np.maximum(2.0 * ks * (e_el - e_normal), 0.0))
    post = np.arange(len(delta)) >= kb
    pos = post & (delta > 0.0)
    neg = post & (delta < 0.0)
    frictional_dev = float(np.max(np.abs(fs_energy[pos] / (kn * delta[pos] * mu) - 1.0))) if pos.any() else None
    fin = run_.summary["dem_final"]
    return {"label": f"C/d = {c} N/m, {level}", "c": c, "level": level, "kb": kb, "fn0": fn0, "strength0": strength0,
            "fs_before": fs_b, "strength_before": strength_b, "fs_trial": fs_trial, "strength_trial": strength_trial,
            "bracket": bool(abs(fs_b) <= strength_b and fs_trial > strength_trial and bonds_b == 1 and bonds_a == 0),
            "rel": abs(abs(fs_b) / strength_b - 1.0), "torque_check": abs(torque_b / R0 - fs_b),
            "fn_after": fn_a, "fs_after": fs_a, "delta_after": delta[kb],
            "shear": fin["bonds_broken_shear"], "tensile": fin["bonds_broken_tensile"],
            "logged": break_log(run_, kb, shear=True), "frictional_dev": frictional_dev,
            "n_frictional_steps": int(pos.sum()), "steps_apart": int(neg.sum()),
            # after the failure with the disks apart: any contact or elastic energy would be a leftover bond
            "leftover_when_apart": int(np.count_nonzero(ts["contacts"][neg]) + np.count_nonzero(e_el[neg])),
            "t": ps["time"], "fs_energy": fs_energy, "fn": kn * delta, "bonds": ts["bonds"], "mu": mu, "cs": cs,
            "run": run_}


def rebound_ratio(vx, contact, k_from):
    """(speed ratio out/in, first contact step) of a disk-disk contact starting after index k_from
    (contact: bool per step); (None, step or None) if there is none or it does not end."""
    on = np.nonzero(contact & (np.arange(len(contact)) > k_from))[0]
    if on.size == 0:
        return None, None
    k_on = int(on[0])
    off = np.nonzero(~contact & (np.arange(len(contact)) > k_on))[0]
    if off.size == 0 or not vx[k_on - 1] < 0:
        return None, k_on
    return float(vx[off[0]] / -vx[k_on - 1]), k_on  # free flight on both sides: speeds are constant there


def rebound_error(ratio):
    """|v_out / v_in - 1|, or None without a rebound (fails any threshold)."""
    return abs(ratio - 1.0) if ratio is not None else None


def test_rebond(case, kn_over_d, ro=""):
    sc = runner.read_scene(SCENE_R)
    p0, p1 = sc["particles"][0], sc["particles"][1]
    r, d = p1["radius"], p0["radius"] + p1["radius"]
    kn, cn = kn_over_d * d, sc["dem"]["cn_over_d"] * d
    m, _ = dem.mass_properties("disk", r, RHO)
    e_fail = cn * cn / (2.0 * kn)                   # bond energy at failure: kn delta^2/2 at kn delta = Cn
    v0 = math.sqrt(2.0 * 1.5 * e_fail / m)          # launch with 1.5 x that energy
    v1 = math.sqrt(2.0 * 0.5 * e_fail / m)          # speed left after the break (energy balance)
    t_c = math.pi * math.sqrt(m / kn)               # contact duration of the disk on a fixed body
    dt = t_c / N_IMPACT
    free_path = v1 * 400 * dt                       # ~400 steps from the break to the wall
    steps = int(2 * 400 + 4 * N_IMPACT + 2 * N_IMPACT) + 200
    xw = p1["x"] + r + free_path
    sets = {"dem.dt": dt, "particles.1.velocity": [v0, 0.0], "walls.0.point": [xw, 0.0], "run.steps": steps,
            **({"dem.kn_over_d": kn_over_d} if ro else {})}  # ro: a round-off run (harness/budget.py)
    run_ = dem.run(case.lbde, SCENE_R, case.work / f"R{ro}" / "full", sets)
    ts, ps = dem.timeseries(run_), dem.particle_series(run_)
    kb = failure_step(run_)
    delta = d - (ps["x"][:, 1] - ps["x"][:, 0])
    touching = delta > 0.0
    wall_gap = xw - ps["x"][:, 1] - r
    k_wall = int(np.nonzero(wall_gap < 0)[0][0]) if (wall_gap < 0).any() else None
    ratio, k_re = rebound_ratio(ps["vx"][:, 1], touching, k_wall if k_wall is not None else kb)
    ke_after = float(ts["dem_kinetic"][kb + 1]) / (0.5 * e_fail) if kb + 1 < len(ts["step"]) else None
    return {"kb": kb, "k_wall": k_wall, "k_recontact": k_re, "ratio": ratio,
            "bonds_after_max": float(ts["bonds"][kb:].max()), "contacts_after": ts["contacts"], "bonds": ts["bonds"],
            "tensile": run_.summary["dem_final"]["bonds_broken_tensile"],
            "created": run_.summary["dem"].get("bonds_created"), "t": ps["time"], "delta": delta,
            "wall_gap": wall_gap, "ke_after_over_expected": ke_after, "run": run_, "e_fail": e_fail, "dt": dt}


def test_later(case, kn_over_d, ro=""):
    sc = runner.read_scene(SCENE_L)
    pts = sc["particles"]
    r = pts[5]["radius"]
    d = pts[4]["radius"] + r
    kn, cn = kn_over_d * d, sc["dem"]["cn_over_d"] * d
    m, _ = dem.mass_properties("disk", r, RHO)
    e_fail = cn * cn / (2.0 * kn)                   # energy a bond holds at failure
    v = math.sqrt(2.0 * 0.5 * e_fail / m)           # approach with half of it: a bond would capture the disk
    t_c = math.pi * math.sqrt(m / kn)
    dt = t_c / N_IMPACT
    gap = pts[5]["x"] - pts[4]["x"] - d
    steps = int(gap / (v * dt)) + 3 * N_IMPACT
    sets = {"dem.dt": dt, "particles.5.velocity": [-v, 0.0], "run.steps": steps,
            **({"dem.kn_over_d": kn_over_d} if ro else {})}  # ro: a round-off run (harness/budget.py)
    run_ = dem.run(case.lbde, SCENE_L, case.work / f"L{ro}" / "full", sets)
    ts, ps = dem.timeseries(run_), dem.particle_series(run_)
    delta = d - (ps["x"][:, 5] - ps["x"][:, 4])
    ratio, k_on = rebound_ratio(ps["vx"][:, 5], delta > 0.0, 0)
    tol = sc["dem"]["bond_tolerance"]
    gaps = {"A": pts[1]["x"] - pts[0]["x"] - 2 * r, "B": pts[3]["x"] - pts[2]["x"] - 2 * r, "C": gap}
    return {"created": run_.summary["dem"].get("bonds_created"), "bonds_min": float(ts["bonds"].min()),
            "bonds_max": float(ts["bonds"].max()), "contacts_max": float(ts["contacts"].max()),
            "contacts_final": float(ts["contacts"][-1]), "ratio": ratio, "k_on": k_on, "gaps": gaps, "tol": tol,
            "t": ps["time"], "bonds": ts["bonds"], "contacts": ts["contacts"], "delta": delta, "run": run_}


def body(case):
    sc_t = runner.read_scene(SCENE_T)
    kn_over_d, ks_over_kn, mu = material(sc_t)
    for s in (SCENE_S, SCENE_R, SCENE_L):
        assert material(runner.read_scene(s)) == (kn_over_d, ks_over_kn, mu), s
    runs, thr, variants = [], [], []

    # ---- T: tension -----------------------------------------------------------------------
    tens = [test_tension(case, kn_over_d, c, R0) for c in COHESIONS] + [test_tension(case, kn_over_d, 1.01, 1.5 * R0)]
    runs += [t["run"] for t in tens]
    variants.append({"name": "T: bonded pair pulled apart (error = |Fn(k_b - 1)/Cn - 1|)",
                     "rows": [report.make_row(t["kb"], t["rel"], None, t["run"], level=t["label"], Cn_N=t["cn"],
                                              Fn_last_bonded_N=t["fn_before"], Fn_trial_at_failure_N=t["fn_trial"],
                                              force_after_failure_N=abs(t["fn_after"]) + abs(t["fs_after"]),
                                              bracketed=t["bracket"], in_bond_breaks_csv=t["logged"],
                                              tensile_breaks=t["tensile"],
                                              shear_breaks=t["shear"]) for t in tens]})
    thr.append(th.equal_to("T: levels where Fn(k_b - 1) >= Cn > kn delta(k_b) (failure exactly at the crossing)",
                           sum(t["bracket"] for t in tens), len(tens)))
    thr.append(th.at_most("T: worst |Fn(k_b - 1)/Cn - 1| (measured failure force vs Cn)",
                          max(t["rel"] for t in tens), LOAD_INCREMENT))
    thr.append(th.equal_to("T: levels that failed once, in tension (bonds_broken_tensile = 1, shear = 0)",
                           sum(t["tensile"] == 1 and t["shear"] == 0 for t in tens), len(tens)))
    thr.append(th.equal_to("T: bond_breaks.csv holds one tensile failure at step k_b", sum(t["logged"] for t in tens),
                           len(tens)))
    thr.append(th.equal_to("T: worst |force| on the fixed disk just after the failure (disks apart) [N]",
                           max(abs(t["fn_after"]) + abs(t["fs_after"]) for t in tens), 0.0))

    # ---- S: shear -------------------------------------------------------------------------
    shear = [test_shear(case, kn_over_d, ks_over_kn, mu, c, lv) for c in COHESIONS
             for lv in ("compression", "touching", "tension")]
    runs += [s["run"] for s in shear]
    variants.append({"name": "S: bonded pair sheared (error = | |Fs(k_b - 1)| / (Fn tan Phi + Cs) - 1 |)",
                     "rows": [report.make_row(s["kb"], s["rel"], None, s["run"], level=s["label"], Fn0_N=s["fn0"],
                                              strength_N=s["strength_before"], Fs_last_bonded_N=abs(s["fs_before"]),
                                              Fs_trial_N=s["fs_trial"], strength_at_failure_N=s["strength_trial"],
                                              bracketed=s["bracket"], in_bond_breaks_csv=s["logged"],
                                              shear_breaks=s["shear"],
                                              tensile_breaks=s["tensile"],
                                              post_failure_frictional_dev=s["frictional_dev"],
                                              torque_over_r_minus_Fs_N=s["torque_check"]) for s in shear]})
    thr.append(th.equal_to("S: cases where |Fs(k_b - 1)| <= Fn tan Phi + Cs < |Fs trial(k_b)|",
                           sum(s["bracket"] for s in shear), len(shear)))
    thr.append(th.at_most("S: worst | |Fs(k_b - 1)|/(Fn tan Phi + Cs) - 1 | (measured failure force vs strength)",
                          max(s["rel"] for s in shear), LOAD_INCREMENT))
    thr.append(th.equal_to("S: cases that failed once, in shear (bonds_broken_shear = 1, tensile = 0)",
                           sum(s["shear"] == 1 and s["tensile"] == 0 for s in shear), len(shear)))
    thr.append(th.equal_to("S: bond_breaks.csv holds one shear failure at step k_b", sum(s["logged"] for s in shear),
                           len(shear)))
    comp = [s for s in shear if s["level"] == "compression"]
    thr.append(th.at_most("S, compression: worst | |Fs|/(Fn tan Phi) - 1 | at every step after the failure "
                          f"while delta > 0 ({sum(s['n_frictional_steps'] for s in comp)} steps)",
                          max(s["frictional_dev"] for s in comp), FRICTIONAL_ROUNDOFF))
    thr.append(th.equal_to("S, compression: steps with delta < 0 after the failure that still show a contact "
                           f"or elastic energy (of {sum(s['steps_apart'] for s in comp)} such steps)",
                           sum(s["leftover_when_apart"] for s in comp), 0))
    apart = [s for s in shear if s["level"] != "compression"]
    thr.append(th.equal_to("S, touching/tension: worst |force| on the fixed disk just after the failure [N]",
                           max(abs(s["fn_after"]) + abs(s["fs_after"]) for s in apart), 0.0))

    # ---- R: no re-bonding after a break ----------------------------------------------------------
    rb = test_rebond(case, kn_over_d)
    runs.append(rb["run"])
    thr.append(th.equal_to("R: bonds after the tensile break, max over the remaining steps", rb["bonds_after_max"], 0))
    thr.append(th.equal_to("R: the broken pair came into contact again (1 = yes)",
                           float(rb["k_recontact"] is not None), 1))
    thr.append(th.at_most("R: |v_out/v_in - 1| of the re-contact (a new bond would hold the disk: <= 0)",
                          rebound_error(rb["ratio"]), REBOUND_LIMIT))

    # ---- L: bonds only at the start ------------------------------------------------------------
    lt = test_later(case, kn_over_d)
    runs.append(lt["run"])
    thr.append(th.equal_to("L: bonds created at the start (pairs A touching, B within the tolerance; not C)",
                           lt["created"], 2))
    thr.append(th.equal_to("L: min over steps of the bond count", lt["bonds_min"], 2))
    thr.append(th.equal_to("L: max over steps of the bond count", lt["bonds_max"], 2))
    thr.append(th.equal_to("L: max contacts (A, B and the later collision of C)", lt["contacts_max"], 3))
    thr.append(th.at_most("L: |v_out/v_in - 1| of pair C's collision (a bond would capture the disk)",
                          rebound_error(lt["ratio"]), REBOUND_LIMIT))
    def as_error(ratio):  # the table needs a number: nan when there was no rebound
        err = rebound_error(ratio)
        return float("nan") if err is None else err

    row_r = report.make_row(N_IMPACT, as_error(rb["ratio"]), None, rb["run"],
                            test="R: break, wall, re-contact", failure_step=rb["kb"], recontact_step=rb["k_recontact"],
                            bonds_after_break_max=rb["bonds_after_max"],
                            ke_after_break_over_expected=rb["ke_after_over_expected"])
    row_l = report.make_row(N_IMPACT, as_error(lt["ratio"]), None, lt["run"],
                            test="L: later contact of pair C", recontact_step=lt["k_on"], bonds_created=lt["created"],
                            bonds_min=lt["bonds_min"], bonds_max=lt["bonds_max"], gap_A_m=lt["gaps"]["A"],
                            gap_B_m=lt["gaps"]["B"], gap_C_m=lt["gaps"]["C"], bond_tolerance_m=lt["tol"])
    variants.append({"name": "R and L: bonds made only at the start, never again (error = |v_out/v_in - 1|)",
                     "rows": [row_r, row_l]})

    # ---- error budget (harness/budget.py): transient runs; round-off from kn/d x (1 + eps) ----------
    bud, eps, kn_ro = budget.Budget(), budget.ROUNDOFF_PERTURBATION, kn_over_d * (1.0 + budget.ROUNDOFF_PERTURBATION)
    wt = max(tens, key=lambda t: t["rel"])
    wt_ro = test_tension(case, kn_ro, wt["c"], wt["r1"], ro="_roundoff")
    bud.add(f"T: worst |Fn(k_b - 1)/Cn - 1| ({wt['label']}, k_b = {wt['kb']})", None, wt["rel"], wt["rel"],
            "Cn (load-step resolution)", None, abs(wt_ro["rel"] - wt["rel"]))
    ws = max(shear, key=lambda q: q["rel"])
    ws_ro = test_shear(case, kn_ro, ks_over_kn, mu, ws["c"], ws["level"], ro="_roundoff")
    bud.add(f"S: worst | |Fs(k_b - 1)|/(Fn tan Phi + Cs) - 1 | ({ws['label']}, k_b = {ws['kb']})", None, ws["rel"], ws["rel"],
            "Fn tan Phi + Cs (load-step resolution)", None, abs(ws_ro["rel"] - ws["rel"]))
    fd = max(s_["frictional_dev"] for s_ in comp)
    bud.add("S, compression: worst | |Fs|/(Fn tan Phi) - 1 | after the failure", None, fd, 0.0,
            "exact: |Fs| = Fn tan Phi (the figure is round-off)", None, double_floor=budget.DOUBLE_EPS)
    f_after = max(abs(t["fn_after"]) + abs(t["fs_after"]) for t in tens)
    bud.add("T: worst |force| just after the failure [N]", None, f_after, 0.0,
            "exact: 0 (no bond, disks apart)", None, double_floor=budget.DOUBLE_EPS * max(abs(t["cn"]) for t in tens))
    for tag, res, fn in (("R", rb, test_rebond), ("L", lt, test_later)):
        e0 = rebound_error(res["ratio"])
        e1 = rebound_error(fn(case, kn_ro, ro="_roundoff")["ratio"])
        bud.add(f"{tag}: |v_out/v_in - 1|", N_IMPACT, as_error(res["ratio"]), as_error(res["ratio"]),
                "analytic (elastic rebound, dt = t_c/200)", None,
                abs(e1 - e0) if e0 is not None and e1 is not None else None)
    thr.append(bud.roundoff_threshold())
    variants.append(bud.variant(roundoff=f"|figure - figure of the run with kn/d x (1 + {eps:g})| (same dimensionless "
                                         "test); double floor: IEEE double eps x the figure's scale"))

    # ---- figures -------------------------------------------------------------------------------
    fig, ax = figures._new("T: normal force of a bonded pair pulled apart")
    for k, t in enumerate(tens):
        fn = np.where(t["bonds"] > 0.5, t["kn"] * t["delta"], 0.0)  # bonded: Fn = kn delta; broken, apart: 0
        ax.plot((t["delta"][0] - t["delta"]) * 1e9, fn * 1e3, "-", lw=1.0, color=f"C{k}", label=t["label"])
        ax.axhline(t["cn"] * 1e3, color=f"C{k}", lw=0.6, ls=":")
        ax.plot((t["delta"][0] - t["delta"][t["kb"] - 1]) * 1e9, t["fn_before"] * 1e3, "o", color=f"C{k}", mfc="none")
    ax.set_xlabel("opening of the pair delta(0) - delta [nm]")
    ax.set_ylabel("normal force Fn [mN] (compression > 0)")
    ax.legend(fontsize=7)
    case.add_figure("tension.png", fig,
                    "T: normal force kn delta of the bonded pair (from the positions "
                 "while bonds = 1) against the opening; dotted: Cn = (Cn/d) d of each level; circles: the force on "
                 "the fixed disk read from particles_final.csv at the last bonded step k_b - 1. After the failure the "
                 "force is zero (disks apart).")
    fig, ax = figures._new("S: shear force of a bonded pair sheared at three normal levels (C/d = 1.01 N/m)")
    for k, s in enumerate([s for s in shear if s["c"] == 1.01]):
        n_ = np.arange(len(s["t"]))
        ax.plot(n_ / s["kb"], s["fs_energy"] * 1e3, "-", lw=1.0, color=f"C{k}", label=f"|Fs|, {s['level']}")
        ax.plot(n_ / s["kb"], (np.where(n_ < s["kb"], s["fn"] * s["mu"] + s["cs"], np.maximum(s["fn"], 0) * s["mu"])
                               ) * 1e3, ":", lw=1.0, color=f"C{k}",
                label=f"Fn tan Phi + Cs, then Fn tan Phi ({s['level']})")
        ax.plot(1.0 - 1.0 / s["kb"], abs(s["fs_before"]) * 1e3, "o", color=f"C{k}", mfc="none")
    ax.set_xlabel("step / failure step k_b [-]")
    ax.set_ylabel("shear force |Fs| [mN]")
    ax.legend(fontsize=7)
    case.add_figure("shear.png", fig,
                    "S: |Fs| at every step from the elastic energy "
                 "(Fs^2/(2 ks) = dem_elastic - kn delta^2/2) against the step over the failure step, with the "
                 "strength Fn tan Phi + Cs before and the friction limit Fn tan Phi after the failure (dotted); "
                 "circles: |Fs| from particles_final.csv at k_b - 1. In compression the pair then slides at exactly "
                 "Fn tan Phi while it backs away, and the force vanishes when delta < 0 (no tension).")
    fig, axes = figures.plt.subplots(1, 2, figsize=(11.0, 4.2))
    ax = axes[0]
    ax.plot(rb["t"] * 1e3, rb["delta"] * 1e9, "-", lw=1.0, label="overlap of the broken pair delta [nm]")
    ax.plot(rb["t"] * 1e3, -rb["wall_gap"] * 1e9, "-", lw=1.0, label="overlap with the wall [nm]")
    ax.plot(rb["t"] * 1e3, rb["bonds"] * 10, "k--", lw=0.8, label="bonds x 10")
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("overlap [nm]; bond count x 10")
    ax.set_title("R: break, bounce off the wall, re-contact", fontsize=10)
    ax.legend(fontsize=7)
    ax = axes[1]
    ax.plot(lt["t"] * 1e3, lt["delta"] * 1e9, "-", lw=1.0, label="overlap of pair C [nm]")
    ax.plot(lt["t"] * 1e3, lt["bonds"], "k--", lw=0.8, label="bonds")
    ax.plot(lt["t"] * 1e3, lt["contacts"], ":", color="C3", lw=1.0, label="contacts")
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("overlap [nm]; counts")
    ax.set_title("L: a later contact does not bond", fontsize=10)
    ax.legend(fontsize=7)
    for a in axes:
        a.grid(True, alpha=0.3)
    case.add_figure("no_rebond.png", fig,
                    "Left (R): overlap of the pair whose bond broke, overlap with "
                 "the wall, and the bond count: the bond breaks once and never returns, though the disks touch "
                 "again. Right (L): pair C comes into contact after the start: contacts rise to 3 but the bond count "
                 "stays 2 (pairs A and B), and the disk rebounds.")

    t0 = tens[1]
    params = {"kn/d": f"{kn_over_d:g} N/m^2", "ks/kn": ks_over_kn, "Phi": f"{sc_t['dem']['friction_deg']:g} deg",
              "C/d = Cs/d = -Cn/d": f"{COHESIONS} N/m", "radius r_0": f"{R0:g} m",
              "T, S: dem.dt (imposed loading, no free disk)": f"{sc_t['dem']['dt']:g} s",
              "load increment per step / strength": LOAD_INCREMENT,
              "example (C/d = 1.01): kn, Cn, failure opening": f"{t0['kn']:.4g} N/m, {t0['cn']:.4g} N, "
                                                                f"{abs(t0['cn']) / t0['kn']:.3g} m beyond touching",
              "R, L: dem.dt = t_c/200": f"{rb['dt']:.4g} s",
              "R, L: bond energy at failure Cn^2/(2 kn)": f"{rb['e_fail']:.4g} J"}
    notes = [
        dem.convention_note("disk", "none (dem.restitution = 1, dem.local_damping = 0)", runs,
                               "two- to six-disk runs, overhead-dominated"),
        "How the failure force is measured: particles_series.csv has positions and velocities only, so the "
        "force at the last bonded step is read from particles_final.csv (fx, fy of the fixed disk = its contact "
        "reaction) of a second run stopped at k_b - 1, and the force just after the failure from a third run "
        "stopped at k_b; the trial force the criterion saw at k_b is kn delta(k_b) (T) or |Fs(k_b - 1)| + ks r "
        "omega dt (S). The shear history at every step comes from dem_elastic; the failure step and mode are "
        "cross-checked with bond_breaks.csv. A per-contact output (i, j, Fn, Fs, bonded, every output step) would "
        "let one run give the force history directly, without reruns or energy inversion.",
        "The shear tests spin disk 1 about its fixed centre, so the normal force stays constant while the "
        "contact point's shear displacement grows (r_1 omega dt per step); in the compression variant disk 1 also "
        "backs away slowly, which lowers Fn during loading and pulls the pair apart after the failure.",
    ]
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
