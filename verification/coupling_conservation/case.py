#!/usr/bin/python3
"""Momentum and mass conservation of the LB-DE coupling, its determinism and its throughput.

Physics
    A fully periodic box (no walls, no body force): whatever momentum the fluid loses, the disks
    gain. The coupling exchanges momentum in three ways, all measured by lbde_coupling_probe
    (probe.cpp: the real code path, scene -> sim::Model -> coupling::Coupler, with compensated sums):
      links  - the momentum exchange F = (f_k(t+) + f_opp(k)(t+1)) e_k (Ladd 1994), by construction
               exactly what the fluid loses through the links in one LB step; the disks receive it
               (paper eqs. 7-8);
      nodes  - a node a disk covers takes its fluid's mass and momentum out of the fluid; a node it
               uncovers is refilled with f^eq(mean density of its fluid neighbours, disk surface
               velocity) (Coupler::refill, unit test UncoveredNodesStartAtEquilibrium...): neither is
               given to / taken from the disk (Coupler::mass_ledger books both);
      average - the disks receive the mean of two consecutive steps' forces (paper 2.2); summed over
               a run this telescopes to (F_first - F_last) dt / 2, a bounded offset, not a drift.

Reference
    Exact balances (no model): (a) fixed disks, uniform start: fluid momentum lost per LB step =
    impulse of that step's link forces, to round-off; (b) a few hundred free disks over 1e4 LB steps:
    change of total (fluid + disk) momentum = node term + averaging term; change of fluid mass =
    node term + link mass term (the mass the bounce-back rule itself adds, sum of f_o - f_k).

Measured
    (a) fixed_disks.toml (64 x 48 nodes, 3 fixed disks), 200 steps checked every step, both schemes;
        the same box without its disks (probe --fluid-only) gives the round-off floor of the fluid step.
    (b) free_disks.toml (400 x 400 nodes, 250 free disks generated with a fixed seed, collisions,
        automatic sub-steps), 1e4 LB steps, simple bounce-back (full mode adds a dilute 40-disk run,
        which separates the link mass term of crowded disks, and Bouzidi).
    (c) Timers of run (b): LB steps/s, DE steps/s and the shares of mapping, collide-stream, forces and
        DEM; determinism: two identical runs (1 and 2 threads) give bitwise equal states.

Thresholds
    (a) max over steps of |momentum residual| / |step force| <= 1e-12 (both schemes);
        mass identity residual / fluid mass <= 1e-12;
    (b) momentum budget unexplained / initial fluid momentum <= 1e-10; mass budget unexplained /
        fluid mass <= 1e-10 (the collide-stream sweep itself conserves mass and momentum to round-off
        only: ~1e-16 per population and step, partly coherent over 1e4 steps of 1.6e5 nodes; the
        per-step identities are checked to 1e-12 in (a)); no disk reached a periodic side (the coupling maps disks inside the
        lattice only);
    (c) equal state hashes of repeated runs with the same thread count.
    Error budget (harness/budget.py): every figure of (a) and (b) is an exact identity (no
    discretization error, no iteration: checked step by step or over a fixed run), i.e. round-off
    itself: the table puts each beside its round-off floor, measured for (a) by the same box without
    disks (probe --fluid-only), and beside the double-precision floor (eps); (c) is bitwise.
"""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import Case, budget, figures, report  # noqa: E402
from harness import baseline as bl  # noqa: E402
from harness import thresholds as th  # noqa: E402

TITLE = "Coupling conservation: exact momentum exchange, momentum and mass budgets, determinism, throughput"
FIXED = HERE / "fixed_disks.toml"
FREE = HERE / "free_disks.toml"
STEP_LIMIT = 1e-12      # (a) relative per-step residual
BUDGET_P_LIMIT = 1e-10  # (b) unexplained momentum / initial fluid momentum (same round-off)
BUDGET_M_LIMIT = 1e-10  # (b) unexplained mass / fluid mass (round-off of 1e4 sweeps of 1.6e5 nodes)
FREE_STEPS = 10000
SCHEMES = [("simple", "simple bounce-back (Ladd)"), ("bouzidi", "Bouzidi interpolated bounce-back")]

# --- regression tolerances against the committed baseline (baseline.json, harness/baseline.py) ---
# (a) and the unexplained residuals are exact balances (round-off): the default floors. (b) 250 free
# disks colliding for 10000 steps are chaotic: their drifts, masses and clearances move by a few
# percent with any change of round-off: 5 %. (c) is throughput (timings): not a baseline figure.
BASELINE = bl.Policy(path=HERE / "baseline.json", row_id=("figure",), rules=[
    ("(c) throughput*", bl.SKIP),
    ("Error budget*: figure / double floor", bl.SKIP),
    ("Error budget*", bl.Tol(abs=1e-11, sense="small")),
    ("(b) *: unexplained_*", bl.Tol(abs=1e-11, sense="small")),
    ("(b) *", bl.Tol(rel=0.05)),
    ("threshold: (b) *smallest distance*", bl.Tol(rel=0.05)),
], why="Exact balances: round-off floors; (b) chaotic free disks: 5 %; (c) timings: not compared.")

REFERENCE = {
    "description": "Exact conservation identities of the coupling, measured through the solver's own "
                   "model with compensated sums: per-step momentum exchange of fixed disks; the total "
                   "(fluid + disks) momentum and fluid mass budgets of a few hundred free disks over 1e4 "
                   "LB steps, attributed to covered/uncovered nodes, the two-step force average and the "
                   "links; bitwise determinism; coupled throughput.",
    "source": "Ladd, J. Fluid Mech. 271 (1994) 285 (momentum exchange, moving bounce-back); Aidun, Lu & "
              "Ding, J. Fluid Mech. 373 (1998) 287 (covered/uncovered nodes); paper sections 2.2-2.3",
}
CASE = Case("coupling_conservation", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE)


def probe_path(lbde: Path) -> Path:
    """lbde_coupling_probe: $LBDE_COUPLING_PROBE, else next to lbde's build tree (verification/)."""
    env = os.environ.get("LBDE_COUPLING_PROBE")
    p = Path(env) if env else Path(lbde).resolve().parent.parent / "verification" / "lbde_coupling_probe"
    if not p.is_file():
        raise FileNotFoundError(f"lbde_coupling_probe not found at {p} (build target lbde_coupling_probe)")
    return p


def probe(exe, scene, steps, every, sets, threads=1, extra=()):
    cmd = [str(exe), str(scene), "--steps", str(steps), "--check-every", str(every), "--threads", str(threads),
           *extra]
    for k, v in sets.items():
        cmd += ["--set", f"{k}=" + (json.dumps(v) if isinstance(v, str) else repr(v))]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=3600)
    if proc.returncode != 0:
        raise RuntimeError(f"probe failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr}")
    return json.loads(proc.stdout)


def generate_disks(path, n, seed=7, lo=10.0e-3, hi=30.0e-3, rmin=0.3e-3, rmax=0.5e-3, gap=0.05e-3):
    """Random sequential placement (fixed seed) of n disks in [lo, hi]^2, gap >= 0.5 h between them."""
    rng = np.random.default_rng(seed)
    disks = []
    while len(disks) < n:
        r = rng.uniform(rmin, rmax)
        x, y = rng.uniform(lo + r, hi - r), rng.uniform(lo + r, hi - r)
        if all((x - a) ** 2 + (y - b) ** 2 >= (r + c + gap) ** 2 for a, b, c in disks):
            disks.append((x, y, r))
    with open(path, "w") as f:
        f.write("x,y,radius\n")
        for x, y, r in disks:
            f.write(f"{x!r},{y!r},{r!r}\n")
    return disks


def body(case):
    exe = probe_path(case.lbde)
    threads = case.threads or 1
    variants, thr, notes = [], [], []

    # (a) fixed disks: per-step exactness -------------------------------------------------------
    fixed = {s: probe(exe, FIXED, 200, 1, {"coupling.bounce_back": s}, threads) for s, _ in SCHEMES}
    floor = probe(exe, FIXED, 200, 1, {}, threads, extra=("--fluid-only",))  # the same fluid, no disks
    rows = []
    for s, label in SCHEMES:
        b = fixed[s]["step_balance"]
        rows.append(report.make_row(64, b["max_rel_momentum_residual"], None, None,
                                    scheme=label, max_abs_residual=b["max_abs_momentum_residual"],
                                    fluid_only_floor_abs=floor["step_balance"]["max_abs_momentum_residual"],
                                    max_rel_mass_residual=b["max_rel_mass_residual"],
                                    mass_relative_change=fixed[s]["mass"]["relative_change"]))
        thr.append(th.at_most(f"(a) {label}: max |fluid momentum lost - link impulse| / |impulse| per step",
                              b["max_rel_momentum_residual"], STEP_LIMIT))
        thr.append(th.at_most(f"(a) {label}: max per-step mass identity residual / fluid mass",
                              b["max_rel_mass_residual"], STEP_LIMIT))
    variants.append({"name": "(a) fixed disks, 200 steps, every step checked (error: max relative momentum residual)",
                     "rows": rows})
    fig, ax = figures._new("(a) Per-step momentum balance, fixed disks")
    for k, (s, label) in enumerate(SCHEMES):
        ser = fixed[s]["series"]
        ax.semilogy(ser["step"], np.maximum(ser["abs_momentum_residual"], 1e-18), figures.MARKERS[k], ms=3,
                    mfc="none", label=f"|residual|, {label}")
    ser = floor["series"]
    ax.semilogy(ser["step"], np.maximum(ser["abs_momentum_residual"], 1e-18), "k.", ms=2,
                label="same box without disk nodes (round-off of the fluid step)")
    ax.set_xlabel("LB step [-]")
    ax.set_ylabel("|momentum residual| [lattice units]")
    ax.legend(fontsize=7)
    case.add_figure("step_balance.png", fig,
                    "(a) Per LB step: |fluid momentum lost - impulse of "
                 "the link forces| (lattice units), against the same quantity in the box without any disk node: "
                 "the coupling adds nothing above the fluid step's own round-off.")

    # (b) free disks: budgets over 1e4 steps ------------------------------------------------------
    runs = [("dense_simple", "250 free disks, simple", 250, "simple")]
    if case.mode == "full":
        runs += [("dilute_simple", "40 free disks, simple", 40, "simple"),
                 ("dense_bouzidi", "250 free disks, Bouzidi", 250, "bouzidi")]
    free = {}
    for tag, label, n, scheme in runs:
        csv = case.work / f"disks_{n}.csv"
        generate_disks(csv, n)
        free[tag] = (label, probe(exe, FREE, FREE_STEPS, 100,
                                  {"dem.particles_csv": str(csv), "coupling.bounce_back": scheme}, threads))
    rows = []
    for tag, (label, j) in free.items():
        m, p = j["mass"], j["momentum_si"]
        p0 = math.hypot(*p["fluid_start"])
        drift = math.hypot(*p["total_change"]) / p0
        unexplained_p = math.hypot(*p["unexplained"]) / p0
        unexplained_m = abs(m["unexplained_kg"]) / m["fluid_start_kg"]
        t = j["timers"]
        rows.append(report.make_row(j["disks"], drift, None, None,
                                    variant=label, steps=j["steps"],
                                    momentum_drift_x=p["total_change"][0] / p0, momentum_drift_y=p["total_change"][1] / p0,
                                    from_nodes_x=p["from_nodes"][0] / p0, from_averaging_x=p["from_averaging"][0] / p0,
                                    averaging_F1_minus_Fn_x=p["averaging_first_minus_last"][0] / p0,
                                    unexplained_momentum=unexplained_p,
                                    mass_drift=m["relative_change"], mass_from_nodes=m["from_nodes_kg"] / m["fluid_start_kg"],
                                    mass_from_links=m["from_links_kg"] / m["fluid_start_kg"],
                                    unexplained_mass=unexplained_m, nodes_covered=m["nodes_covered"],
                                    nodes_uncovered=m["nodes_uncovered"], min_edge_clearance_h=j["min_edge_clearance_nodes"],
                                    lb_steps_per_s=t["lb_steps_per_s"], dem_steps_per_s=t["dem_steps_per_s"]))
        rows[-1]["wall_time_s"] = t["total_s"]
        rows[-1]["mlups"] = t["mlups"]
        thr.append(th.at_most(f"(b) {label}: unexplained total momentum change / initial fluid momentum",
                              unexplained_p, BUDGET_P_LIMIT))
        thr.append(th.at_most(f"(b) {label}: unexplained fluid mass change / fluid mass", unexplained_m, BUDGET_M_LIMIT))
        thr.append(th.at_least(f"(b) {label}: smallest distance of a disk to a periodic side [nodes]",
                               j["min_edge_clearance_nodes"], 1.0))
    # error budget (harness/budget.py): exact identities, round-off themselves
    bud = budget.Budget()
    fl_abs = floor["step_balance"]["max_abs_momentum_residual"]
    for s, label in SCHEMES:
        b = fixed[s]["step_balance"]
        bud.add(f"(a) {label}: max |momentum residual| per step [lattice units]", 64, b["max_abs_momentum_residual"],
                0.0, "exact: link impulse = fluid momentum lost", "n/a: per-step identity", fl_abs)
        bud.add(f"(a) {label}: max per-step mass identity residual / fluid mass", 64, b["max_rel_mass_residual"], 0.0,
                "exact: mass identity", "n/a: per-step identity", double_floor=budget.DOUBLE_EPS)
    for tag, (label, j) in free.items():
        p0 = math.hypot(*j["momentum_si"]["fluid_start"])
        bud.add(f"(b) {label}: unexplained momentum change / initial fluid momentum", j["disks"],
                math.hypot(*j["momentum_si"]["unexplained"]) / p0, 0.0, "exact: momentum budget",
                "n/a: fixed run", double_floor=budget.DOUBLE_EPS)
        bud.add(f"(b) {label}: unexplained fluid mass change / fluid mass", j["disks"],
                abs(j["mass"]["unexplained_kg"]) / j["mass"]["fluid_start_kg"], 0.0, "exact: mass budget",
                "n/a: fixed run", double_floor=budget.DOUBLE_EPS)
    budget_variant = bud.variant(roundoff="(a) momentum: max |residual| of the same box without disks (probe "
                                          "--fluid-only, the fluid step's own round-off); double floor: IEEE double eps")
    variants.append({"name": f"(b) free disks, {FREE_STEPS} LB steps (error: |total momentum change| / "
                             "initial fluid momentum; all columns relative to the initial fluid momentum or mass)",
                     "rows": rows})

    label, j = free["dense_simple"]
    p, m = j["momentum_si"], j["mass"]
    p0 = math.hypot(*p["fluid_start"])
    fig, (ax1, ax2) = figures.plt.subplots(1, 2, figsize=(9, 4))
    names = ["fluid", "disks", "total", "nodes", "average", "unexplained"]
    vals = [p["fluid_change"][0], p["disks_change"][0], p["total_change"][0], p["from_nodes"][0],
            p["from_averaging"][0], p["unexplained"][0]]
    ax1.bar(names, np.asarray(vals) / p0, color=["C0", "C1", "C2", "C3", "C4", "k"])
    ax1.set_ylabel("x-momentum change / initial fluid momentum [-]")
    ax1.set_title(f"momentum over {j['steps']} steps", fontsize=9)
    ax1.tick_params(axis="x", labelrotation=30)
    names = ["fluid", "nodes", "links", "unexplained"]
    vals = [m["fluid_change_kg"], m["from_nodes_kg"], m["from_links_kg"], m["unexplained_kg"]]
    ax2.bar(names, np.asarray(vals) / m["fluid_start_kg"], color=["C0", "C3", "C5", "k"])
    ax2.set_ylabel("fluid mass change / fluid mass [-]")
    ax2.set_title("fluid mass", fontsize=9)
    for ax in (ax1, ax2):
        ax.grid(True, axis="y", alpha=0.3)
    case.add_figure("budget.png", fig,
                    f"(b) {label}: change over the run of the x-momentum (fluid, "
                 "disks, total, and the sources of the total: covered/uncovered nodes, two-step average, "
                 "unexplained) and of the fluid mass (nodes, links, unexplained).")

    # (c) throughput and determinism --------------------------------------------------------------
    t = j["timers"]
    parts = {"mapping": t["map_s"], "collide-stream": t["collide_stream_s"], "forces": t["forces_s"], "DEM": t["dem_s"]}
    fig, ax = figures._new(f"(c) Time per part, {label} ({threads} thread)")
    ax.bar(list(parts), [100 * v / t["total_s"] for v in parts.values()])
    ax.set_ylabel("share of the coupled step time [%]")
    case.add_figure("throughput.png", fig,
                    f"(c) Shares of the coupled step in run (b): "
                 f"{t['lb_steps_per_s']:.1f} LB steps/s, {t['dem_steps_per_s']:.0f} DE steps/s "
                 f"({j['cells']} nodes, {j['disks']} disks).")
    csv = case.work / "disks_250.csv"
    hashes = {}
    for nt in (1, 2):
        hashes[nt] = [probe(exe, FREE, 150, 1000, {"dem.particles_csv": str(csv)}, nt)["state_hash"] for _ in range(2)]
    same = all(h[0] == h[1] for h in hashes.values())
    thr.append(th.equal_to("(c) repeated runs bitwise equal at 1 and at 2 threads (1 = yes)", 1.0 if same else 0.0, 1.0))
    notes.append("Determinism: state hashes (final populations and disk states) of two 150-step runs of scene (b): "
                 + "; ".join(f"{nt} thread(s): {h[0]}, {h[1]}" for nt, h in hashes.items())
                 + (". The 1- and 2-thread hashes are equal too." if hashes[1][0] == hashes[2][0]
                    else ". The 1- and 2-thread states differ (allowed: same input and thread count only)."))
    rows = [report.make_row(j["disks"], 0.0, None, None, lb_steps_per_s=t["lb_steps_per_s"],
                            dem_steps_per_s=t["dem_steps_per_s"], mlups=t["mlups"],
                            **{f"share_{k}": v / t["total_s"] for k, v in parts.items()})]
    rows[0]["wall_time_s"] = t["total_s"]
    rows[0]["steps"] = t["lb_steps"]
    variants.append({"name": f"(c) throughput of run (b), {threads} thread (error column unused)", "rows": rows})

    work = [{"label": lab, "wall": [jj["timers"]["total_s"]], "error": [abs(jj["mass"]["relative_change"])]}
            for lab, jj in free.values()]
    case.add_figure("work_precision.png", figures.work_precision_figure(
        work, ylabel="|fluid mass drift| over the run [-]", title="Mass drift against wall time, runs (b)"),
                    "Relative fluid-mass drift of the free-disk runs against "
                 "their coupled-step wall time.")

    lm = m["from_links_kg"] / m["fluid_start_kg"]
    notes += [
        f"(b) Momentum: the total momentum changed by {math.hypot(*p['total_change']) / p0:.3e} of the initial fluid "
        f"momentum; the two-step average accounts for {p['from_averaging'][0] / p0:.3e} (x), exactly "
        "(F_first - F_last) dt / 2: the first LB step is not averaged (no previous force) and the disks start at "
        "rest in the moving fluid, so F_first is large; this is an offset, not a drift. Covered/uncovered nodes "
        f"account for {p['from_nodes'][0] / p0:.3e} (x): their momentum is not given to the disks.",
        f"(b) Mass: the fluid mass changed by {m['relative_change']:.3e}; refilled minus covered nodes "
        f"{m['from_nodes_kg'] / m['fluid_start_kg']:.3e}, the links {lm:.3e}. The links exchange the mass "
        "sum (f_o - f_k) = -sum 2 alpha_k V_b . e_k (paper eq. 6, alpha_k = 3 w_k rho_FB): over the opposite link "
        "pairs of an isolated convex disk (each lattice line enters and leaves it once) it cancels up to the "
        "density difference between the two ends; the pairs break where disks come within a node of each other "
        "(a line enters one disk from another one's solid node). Full mode compares 40 (dilute) with 250 disks.",
        f"(c) Throughput (single thread, shared 2-core machine): {t['lb_steps_per_s']:.1f} LB steps/s "
        f"({t['mlups']:.1f} MLUPS on {j['cells']} nodes), {t['dem_steps_per_s']:.0f} DE steps/s with "
        f"{j['disks']} disks; shares: " + ", ".join(f"{k} {100 * v / t['total_s']:.1f} %" for k, v in parts.items())
        + ". Mapping re-marks the old and new bounding boxes of every disk and rescans the links of the disks "
        "within two nodes of a changed node only; forces are the bounce-back on every link.",
    ]
    params = {"(a) lattice": "64 x 48, 3 fixed disks, u0 = (0.02, 0.005) lattice", "(b) lattice": "400 x 400, h = 0.1 mm",
              "(b) disks": "radius 3-5 h, density 2650 kg/m^3, seed 7, in the central 200 h x 200 h",
              "(b) u0": "(0.01, 0.004) lattice", "(b) steps": FREE_STEPS, "threads": threads,
              "probe": str(exe)}
    variants.append(budget_variant)
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


if __name__ == "__main__":
    sys.exit(CASE.main(body))
