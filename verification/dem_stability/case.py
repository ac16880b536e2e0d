#!/usr/bin/python3
"""Time-step safety of the DE engine: refusal above the critical step, divergence detection.

Physics
    Velocity Verlet (the engine's integrator) applied to a linear spring of frequency w is stable
    iff w dt < 2 (e.g. Hairer, Lubich & Wanner, Geometric Numerical Integration, 2nd ed. (2006),
    ch. I.5). The engine bounds the highest frequency of any packing of the present disks
    (Gershgorin bound with each disk's largest possible number of neighbours; solver/dem/
    critical_step.cpp), gives dt_crit = 2 / w_bound and refuses a DE step above
    dem.safety x dt_crit unless dem.force_dt = true; a forced unstable run must stop with a
    divergence report, never write NaN.
    Scenes: stab_pair.toml (one free disk bonded to a fixed one: a single spring, w = sqrt(kn/m),
    exact limit dt = 2/w), stab_packing.toml (a prestressed hexagonal patch of 100 disks in a box).

Tests
    A  refusal: for both scenes, dt = dem.safety x dt_crit (from summary.json dem.dt_allowed of a
       zero-step run) is accepted, dt = (1 + REL_ABOVE) x that and (1 + REL_ABOVE) x dt_crit are
       refused: exit status 2, one stderr line naming dem.dt, no summary.json claiming success.
    B  the exact limit: stab_pair forced at w dt = W_DT_STABLE (< 2) runs to the end (exit 0) with a
       bounded kinetic energy; forced at w dt = W_DT_UNSTABLE (> 2) it stops: exit 3, summary.json
       status "diverged" with the step.
    C  the packing forced at dt = PACKING_FACTORS x dt_crit: its true limit is not known, so each run
       must either complete (exit 0) or stop as a divergence (exit 3) as above, and at least one
       must diverge (the detection is exercised on a many-contact system).
    For every diverged run: the failure names the offending particle or contact (acceptance
    criterion), the step agrees with the rows written, and no output file holds a NaN or inf.
    The bound itself is checked to be conservative for the single spring: dt_crit <= 2/w.

Thresholds (named constants below): all counts must be complete (equal_to), the bound ratio
dt_crit / (2/w) <= 1, kinetic energy of the stable forced runs <= KINETIC_BOUND x the initial one.
Error budget (harness/budget.py): the counts are exact outcomes (no numerical error to budget); the
two numeric figures have no discretization error (the bound is a closed form; the stable runs' kinetic
energy is bounded by the initial one by Verlet's discrete invariant, exactly): the bound ratio's
round-off floor is |ratio - ratio of a zero-step run with kn/d x (1 + 1e-14)| (the ratio does not
depend on kn), and max E_kin / E_kin(0) - 1 is itself round-off, beside the double floor.
"""
import json
import math
import re
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, budget, dem, figures, report, runner  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "DEM: time-step refusal above the critical step and divergence detection"
SCENE_PAIR, SCENE_PACK = HERE / "stab_pair.toml", HERE / "stab_packing.toml"
REL_ABOVE = 1e-9                               # "just above": relative excess of the refused steps
W_DT_STABLE = (1.9, 1.98, 1.998)              # w dt below the exact limit 2
W_DT_UNSTABLE = (2.002, 2.02, 2.2, 3.0)       # above it
PACKING_FACTORS = (1.5, 2.5, 3.0, 5.0)        # forced packing steps, x dt_crit (its true limit is not known)
STEPS_PAIR, STEPS_PACK = 2000, 2000
PACK_N, PACK_OVERLAP, PACK_V = 10, 0.01, 0.01  # 10 x 10 disks, overlap 1 % of r, random speeds 0.01 m/s
SEED = 7

# --- thresholds, next to the reference they check ----------------------------------------
KINETIC_BOUND = 1.0 + 1e-9   # stable Verlet on a spring started at zero elongation: the invariant
                             # m v^2/2 + k x^2 (1 - (w dt/2)^2)/2 bounds the kinetic energy by the initial one

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
# Runs forced above the stable step grow exponentially: where they stop and how much energy they
# reach amplify round-off, so the forced runs' rows get 5 %; counts and the other figures are exact
# or deterministic (default).
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",), rules=[("B, C: forced runs*", bl.Tol(rel=0.05))],
                     why="Forced (diverging) runs: 5 %; counts exact; the rest default.")

REFERENCE = {
    "description": "A DE step above dem.safety x dt_crit is refused (exit 2 naming dem.dt); a forced step above "
                   "the true stability limit (w dt > 2 for one spring, velocity Verlet) ends the run with exit 3, "
                   "summary.json status \"diverged\", the step and the offending particle or contact, and no NaN "
                   "in the outputs; below the limit a forced run completes.",
    "source": "Velocity Verlet stability w dt < 2: Hairer, Lubich & Wanner, Geometric Numerical Integration, 2nd ed. "
              "(2006), ch. I; critical DE step: paper section 2.1 (dt_DE below a critical step), O'Sullivan & Bray, "
              "Eng. Comput. 21, 278-303 (2004)",
}
CASE = Case("dem_stability", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)

NAMED = re.compile(r"\bdisk \d+|\bcontact of disks? \d+")   # the engine's way of naming a particle or contact


def make_packing(path: Path, size: float, r: float):
    """A hexagonal patch PACK_N x PACK_N of disks of radius r, neighbour overlap PACK_OVERLAP r, centred."""
    rng = np.random.default_rng(SEED)
    a = (2.0 - PACK_OVERLAP) * r                     # centre distance of neighbours
    rows = []
    for j in range(PACK_N):
        for i in range(PACK_N):
            rows.append(((i + 0.5 * (j % 2)) * a, j * a * math.sqrt(3.0) / 2.0))  # triangular lattice
    xy = np.array(rows)
    xy += 0.5 * size - 0.5 * (xy.max(axis=0) + xy.min(axis=0))
    v = rng.normal(0.0, PACK_V / math.sqrt(2.0), xy.shape)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as f:
        f.write("x,y,radius,vx,vy\n")
        for (x, y), (vx, vy) in zip(xy, v):
            f.write(f"{x!r},{y!r},{r!r},{vx!r},{vy!r}\n")


def files_finite(out: Path):
    """(all finite?, files checked): every number in the CSVs and summary.json the run wrote."""
    ok, names = True, []
    for p in sorted(Path(out).glob("*.csv")):
        names.append(p.name)
        c = runner.read_csv(p)
        ok = ok and all(np.all(np.isfinite(v)) for v in c.values())
    s = Path(out) / "summary.json"
    if s.is_file():
        names.append(s.name)
        text = s.read_text()
        ok = ok and not re.search(r"\bNaN\b|\bInfinity\b|\bnan\b|\binf\b", text)
        json.loads(text)  # valid JSON
    return ok, names


def allowed(case, scene, tag, sets):
    """(dt_allowed, dt_crit) from summary.json of a zero-step run."""
    r_ = dem.run(case.lbde, scene, case.work / tag / "probe", {**sets, "run.steps": 0})
    return float(r_.summary["dem"]["dt_allowed"]), float(r_.summary["dem"]["dt_crit"])


def refusal_tests(case, scene, tag, sets):
    dt_allowed, dt_crit = allowed(case, scene, tag, sets)
    rows = []
    for name, dt, expect in (("dt = safety x dt_crit", dt_allowed, 0),
                             (f"dt = (1 + {REL_ABOVE:g}) safety x dt_crit", dt_allowed * (1.0 + REL_ABOVE), 2),
                             (f"dt = (1 + {REL_ABOVE:g}) dt_crit", dt_crit * (1.0 + REL_ABOVE), 2)):
        out = case.work / tag / f"refuse_{len(rows)}"
        rr = runner.run_raw(case.lbde, scene, out, {**sets, "dem.dt": dt, "run.steps": 10})
        lines = [ln for ln in rr.stderr.splitlines() if ln.strip()]
        names_key = len(lines) == 1 and "'dem.dt'" in lines[0]
        ok_summary = rr.summary is None or rr.summary.get("status") != "ok"
        passed = rr.returncode == expect and (expect == 0 or (names_key and ok_summary))
        rows.append({"test": f"{tag}: {name}", "dt_s": dt, "exit": rr.returncode, "expected_exit": expect,
                     "message": lines[0] if lines else "", "pass": passed, "run": rr})
    return rows, dt_allowed, dt_crit


def divergence_row(label, rr, steps):
    """What a forced run reported."""
    fail = (rr.summary or {}).get("failure", {})
    text = " ".join(str(fail.get(k, "")) for k in ("where", "quantity"))
    ts_path = rr.out / "timeseries.csv"
    rows_written = len(runner.read_csv(ts_path)["step"]) if ts_path.is_file() else 0
    finite, files = files_finite(rr.out)
    diverged = rr.returncode == 3 and (rr.summary or {}).get("status") == "diverged"
    step = fail.get("step")
    m = NAMED.search(text)
    return {"label": label, "exit": rr.returncode, "status": (rr.summary or {}).get("status"), "step": step,
            "diverged": diverged, "named": m.group(0) if m else "", "finite": finite, "files": files,
            # timeseries rows are steps 0 .. step-1 when the run stops in step `step`
            "step_consistent": bool(diverged and isinstance(step, int) and rows_written == step),
            "message": text.strip(), "completed": rr.returncode == 0 and (rr.summary or {}).get("status") == "ok",
            "steps": steps, "rr": rr}


def body(case):
    pair = runner.read_scene(SCENE_PAIR)
    p1 = pair["particles"][1]
    m, _ = dem.mass_properties(pair["dem"]["mass_convention"], p1["radius"], pair["dem"]["density"],
                                  pair["dem"]["thickness"])
    kn = pair["dem"]["kn_over_d"] * (pair["particles"][0]["radius"] + p1["radius"])  # kn = (kn/d)(r_0 + r_1)
    w = math.sqrt(kn / m)                          # bonded to a fixed disk: m* = m, w = sqrt(kn/m)
    dt_limit = 2.0 / w                             # velocity Verlet: stable iff w dt < 2
    pack = runner.read_scene(SCENE_PACK)
    r_pack = 2.53e-4
    make_packing(case.work / "packing.csv", pack["domain"]["lx"], r_pack)
    pack_sets = {"dem.particles_csv": str(case.work / "packing.csv")}

    # ---- A: refusal --------------------------------------------------------------------------
    ref_pair, allowed_pair, crit_pair = refusal_tests(case, SCENE_PAIR, "pair", {})
    ref_pack, allowed_pack, crit_pack = refusal_tests(case, SCENE_PACK, "packing", pack_sets)
    refusals = ref_pair + ref_pack

    # ---- B: the exact limit of one spring ----------------------------------------------------------
    forced = []
    for wdt in W_DT_STABLE + W_DT_UNSTABLE:
        rr = runner.run_raw(case.lbde, SCENE_PAIR, case.work / "pair" / f"forced_wdt{wdt}",
                            {"dem.dt": wdt / w, "dem.force_dt": True, "run.steps": STEPS_PAIR})
        row = divergence_row(f"pair, w dt = {wdt:g}", rr, STEPS_PAIR)
        row["wdt"] = wdt
        if (rr.out / "timeseries.csv").is_file():
            ts = runner.read_csv(rr.out / "timeseries.csv")
            row["kinetic_max_over_initial"] = float(ts["dem_kinetic"].max() / ts["dem_kinetic"][0])
            row["energy_history"] = (ts["step"], ts["dem_kinetic"] + ts["dem_elastic"])
        forced.append(row)
    # ---- C: an unstable packing -----------------------------------------------------------------
    for fct in PACKING_FACTORS:
        rr = runner.run_raw(case.lbde, SCENE_PACK, case.work / "packing" / f"forced_x{fct}",
                            {**pack_sets, "dem.dt": fct * crit_pack, "dem.force_dt": True, "run.steps": STEPS_PACK})
        row = divergence_row(f"packing, dt = {fct:g} dt_crit", rr, STEPS_PACK)
        if (rr.out / "timeseries.csv").is_file():
            ts = runner.read_csv(rr.out / "timeseries.csv")
            row["energy_history"] = (ts["step"], ts["dem_kinetic"] + ts["dem_elastic"])
        forced.append(row)

    stable = [f for f in forced if f.get("wdt", 3.0) < 2.0]
    unstable = [f for f in forced if "wdt" in f and f["wdt"] > 2.0]
    packing = [f for f in forced if "wdt" not in f]
    diverged = [f for f in forced if f["diverged"]]
    thr = [
        th.equal_to("A: refusal tests with the expected exit status, a one-line message naming dem.dt, no "
                    "summary claiming success", sum(r["pass"] for r in refusals), len(refusals)),
        th.at_most("A: engine bound for one spring, dt_crit / (2/w) (must be conservative)", crit_pair / dt_limit, 1.0),
        th.equal_to(f"B: forced runs below the exact limit (w dt = {W_DT_STABLE}) that complete with exit 0",
                    sum(f["completed"] for f in stable), len(stable)),
        th.at_most("B: max kinetic energy / initial of those runs", max(f["kinetic_max_over_initial"] for f in stable),
                   KINETIC_BOUND),
        th.equal_to(f"B: forced runs above the exact limit (w dt = {W_DT_UNSTABLE}) that stop with exit 3 and "
                    "status \"diverged\"", len([f for f in unstable if f["diverged"]]), len(unstable)),
        th.equal_to(f"C: forced packing runs ({PACKING_FACTORS} x dt_crit) that either complete (exit 0) or stop "
                    "as a divergence (exit 3)", sum(f["completed"] or f["diverged"] for f in packing), len(packing)),
        th.at_least("C: forced packing runs that diverged", sum(f["diverged"] for f in packing), 1),
        th.equal_to("B, C: diverged runs whose failure names the offending particle or contact",
                    sum(bool(f["named"]) for f in diverged), len(diverged)),
        th.equal_to("B, C: diverged runs whose failure step matches the rows written (steps 0 .. step - 1)",
                    sum(f["step_consistent"] for f in diverged), len(diverged)),
        th.equal_to("A, B, C: runs whose outputs are all finite (no NaN or inf in any CSV or summary.json)",
                    sum(files_finite(r["run"].out)[0] for r in refusals) + sum(f["finite"] for f in forced),
                    len(refusals) + len(forced)),
    ]

    # error budget (harness/budget.py): exact figures; the bound ratio with kn/d x (1 + eps)
    eps = budget.ROUNDOFF_PERTURBATION
    kn_ro = pair["dem"]["kn_over_d"] * (1.0 + eps)
    _, crit_ro = allowed(case, SCENE_PAIR, "pair_roundoff", {"dem.kn_over_d": kn_ro})
    ratio, ratio_ro = crit_pair / dt_limit, crit_ro / (dt_limit / math.sqrt(1.0 + eps))  # 2/w ~ kn^-1/2
    bud = budget.Budget()
    bud.add("A: engine bound for one spring, dt_crit / (2/w)", None, ratio, 0.0,
            "exact: closed-form bound (no discretization)", "n/a: closed form", abs(ratio_ro - ratio))
    k_max = max(f["kinetic_max_over_initial"] for f in stable)
    bud.add("B: max kinetic energy / initial - 1 of the stable forced runs", STEPS_PAIR, k_max - 1.0, 0.0,
            "exact: <= 0 by the discrete invariant (the figure is round-off)", None, double_floor=budget.DOUBLE_EPS)

    variants = [
        bud.variant(roundoff=f"|figure - figure with kn/d x (1 + {eps:g})|; double floor: IEEE double eps"),
        {"name": "A: refusal of a DE step above dem.safety x dt_crit (N column = expected exit status)",
         "rows": [report.make_row(r["expected_exit"], float(r["exit"] != r["expected_exit"]), None, None,
                                  test=r["test"], dt_s=r["dt_s"], exit=r["exit"],
                                  verdict="ok" if r["pass"] else "WRONG",
                                  message=r["message"]) for r in refusals]},
        {"name": "B, C: forced runs (N column = steps asked; error = 0 if the outcome is as expected, else 1)",
         "rows": [report.make_row(f["steps"], 0.0 if (f["completed"] if f in stable else f["diverged"] if f in unstable
                                                     else f["completed"] or f["diverged"]) else 1.0, None,
                                  f["rr"] if f["rr"].summary and "steps" in f["rr"].summary else None,
                                  forced_run=f["label"], exit=f["exit"], status=f["status"], failure_step=f["step"],
                                  names=f["named"] or "(none)", outputs_finite=f["finite"],
                                  kinetic_max_over_initial=f.get("kinetic_max_over_initial"),
                                  message=f["message"][:300]) for f in forced]},
    ]
    fig, axes = figures.plt.subplots(1, 2, figsize=(12.0, 4.4))
    for f in forced:
        if "energy_history" not in f:
            continue
        s_, e_ = f["energy_history"]
        ax = axes[0] if "wdt" in f else axes[1]
        # packing: row 0 of timeseries.csv misses the initial elastic energy (contacts are detected only in the
        # first step), so its energies are shown relative to row 1
        ref = e_[0] if "wdt" in f else e_[min(1, len(e_) - 1)]
        ax.semilogy(s_, np.maximum(e_ / ref, 1e-17), "o-" if f["diverged"] else "-", ms=3, lw=0.8,
                    label=f["label"] + (f" (stopped at step {f['step']})" if f["diverged"] else ""))
    axes[0].set_title("one spring (exact limit w dt = 2)", fontsize=10)
    axes[0].set_xlim(0, 60)
    axes[1].set_title("100-disk packing", fontsize=10)
    axes[1].set_xlim(0, 60)
    axes[0].set_ylabel("(E_kin + E_el) / E(row 0) [-]")
    axes[1].set_ylabel("(E_kin + E_el) / E(row 1) [-]")
    for ax in axes:
        ax.set_xlabel("step [-]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    case.add_figure("forced.png", fig,
                    (
        "Total energy (timeseries.csv) of the forced runs over their first 60 steps, up to the last row written. "
        "Left: below w dt = 2 the total swings (the elastic part reaches up to 1/(1 - (w dt/2)^2) times the initial "
        "energy, the kinetic part never exceeds it) but stays bounded; above, it grows geometrically and the run "
        "is stopped within a few steps. Right: the packing relative to the energy of row 1 (row 0 lacks the "
        "initial elastic energy, see the notes); at 1.5 dt_crit it runs on (friction dissipates the released "
        "prestress)."))

    params = {"pair: kn, m, w, exact limit 2/w": f"{kn:.4g} N/m, {m:.4g} kg, {w:.4g} rad/s, {dt_limit:.5g} s",
              "pair: engine dt_crit, dt_allowed": f"{crit_pair:.5g} s, {allowed_pair:.5g} s",
              "packing: disks, overlap, engine dt_crit, dt_allowed":
                  f"{PACK_N * PACK_N}, {PACK_OVERLAP:g} r, {crit_pack:.5g} s, {allowed_pack:.5g} s",
              "dem.safety": pair["dem"].get("safety", 0.8), "w dt tested": str(W_DT_STABLE + W_DT_UNSTABLE),
              "packing forced at": f"{PACKING_FACTORS} x dt_crit"}
    runs_ok = [r["run"] for r in refusals if r["run"].summary and "dem_disk_steps_per_s" in r["run"].summary]
    runs_ok += [f["rr"] for f in stable if f["rr"].summary and "dem_disk_steps_per_s" in f["rr"].summary]
    unnamed = [f for f in diverged if not f["named"]]
    notes = [
        dem.convention_note("disk", "none (dem.restitution = 1, dem.local_damping = 0); the packing has "
                               "friction (Phi = 20 deg, ks/kn = 0.4), the spring none", runs_ok,
                               "small systems, overhead-dominated"),
        "The engine's bound is conservative by design (any packing of these disks, each with its largest possible "
        f"number of neighbours): for the single spring dt_crit = {crit_pair:.4g} s against the exact limit "
        f"{dt_limit:.4g} s (ratio {crit_pair / dt_limit:.3f}). Steps between the two are refused unless forced, and "
        "forced steps below the exact limit are stable, as they must be.",
    ]
    notes.append("Output defect seen here: row 0 of timeseries.csv (the state before the first step) reports "
                 "contacts = 0 and dem_elastic = 0 for the prestressed packing, whose disks overlap from the start; "
                 "the contacts appear only in row 1, after the first force evaluation. The initial total energy "
                 "read from the outputs is therefore too low by the initial elastic energy (the engine's own "
                 "energy budget is rebased in the first step and is not affected).")
    if unnamed:
        notes.insert(0, "RESULT: " + f"{len(unnamed)} of {len(diverged)} diverged runs do not name the offending "
                     "particle or contact: they were stopped by the system-level check (kinetic energy above 10 x the "
                     "energy put in), whose report gives only the total energy, e.g. \"" + unnamed[0]["message"][:220]
                     + "...\". summary.json failure.where is \"discrete elements\" for every DEM divergence; the "
                     "engine's DivergenceError carries where/index/other/value but lbde passes on only its text. "
                     "The case fails on this criterion until the engine names the disk (largest kinetic energy) in "
                     "that check and the summary carries the structured fields.")
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
