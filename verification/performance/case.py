#!/usr/bin/python3
"""Performance: memory bandwidth, LB kernels, structured and coupled scenes, DEM throughput.

What runs
    lbde_bench (solver/bench, Google Benchmark) measures in one process and one run:
    (1) the machine's memory bandwidth: a STREAM-style copy (McCalpin, "Copy") with ordinary and
        with non-temporal stores, arrays four times the last-level cache, 1 and 2 threads;
    (2) the LB step on a doubly periodic 2048 x 2048 lattice, BGK and TRT in double precision:
        in place (AA pattern, one array), two lattices with ordinary / with streaming stores, and
        "automatic" (what a solver run chooses: in place here), 1 and 2 threads; and BGK against the
        lattice size (64^2 .. 4096^2: cache-resident to memory-bound);
    (3) scenes with structure: a channel (walls, Zou-He ends, 4096 x 1024), the disk-drag scene
        (Schaefer & Turek 1996 geometry, a fixed disk through the coupling, 200 nodes across the
        disk) and a HET-like coupled scene (600 x 200, several hundred free bonded disks), whole
        steps and a split of the step into mapping, collide-stream, boundaries, disk links, forces
        and DEM, timed from outside through the public APIs (solver/bench/scenes.hpp);
    (4) DEM throughput on dense bonded packings at rest (coordination about 4) of 1e3, 1e4, 1e5
        disks, 1 and 2 threads;
    and checks that the LB state after N steps is bitwise identical with 1 and 2 threads.

Derived quantities (each with its source)
    MLUPS = lattice nodes x steps / wall time / 1e6 (all nodes, solid ones included).
    Roofline MLUPS = B_nt / 144 B: measured non-temporal copy bandwidth over 9 reads + 9 writes
        of 8 B per node (Williams, Waterman & Patterson, CACM 52(4) 2009, roofline; Wellein et al.,
        Comput. Fluids 35 (2006) for the LB byte count).
    Bytes per update: the sweep's own traffic model (lb::sweep_traffic: lines read, lines written
        whole with streaming stores, ordinary lines with their write-allocate read;
        lb::sweep_traffic_in_place: each line read once and written back once, 144 B).
    Effective bandwidth = MLUPS x bytes per update; its ratio to the measured copy bandwidth.
    Copy bandwidth counted as STREAM does: 16 B per element (write-allocate not counted).
    Disk-steps per second = disks x DE steps / wall time; cost per disk-step = its inverse.

Noise
    The machine is shared. Every measurement is repeated (full: 10 to 40 repetitions) and the best
    (shortest) repetition is reported; the copy, the periodic kernels, the scenes and the DEM run
    in two passes (before and after the size sweep), their repetitions pooled, with the median, the spread between them, the 1-minute
    load average at each repetition and the CPU share = process CPU time / (threads x wall time)
    of the best repetition (1 when the process had its cores all the time).

Thresholds (judged)
    Only correctness: the benchmark ran and wrote its JSON; every determinism check (1 vs 2 threads,
    streaming vs ordinary stores) is bitwise identical. Timing targets are measured and tabulated
    (met / not met), never judged. No error budget applies (harness/budget.py): no judged figure is an
    error (the report says so in a note).

Modes
    gate: lbde_bench --smoke (small sizes, one repetition: checks that it runs, not the numbers);
    full: the whole benchmark (a few minutes).

lbde_bench is looked up next to lbde: Path(--lbde).parent / "bench" / "lbde_bench" (the build
tree's layout: build/<preset>/solver/lbde and build/<preset>/solver/bench/lbde_bench), or taken
from the environment variable LBDE_BENCH. The raw JSON is kept as lbde_bench.json in the report
folder. Reproduce: build/release/solver/bench/lbde_bench --json out.json (see solver/bench/README.md).
"""
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
from harness import baseline as bl  # noqa: E402
from harness import Case  # noqa: E402
from harness import thresholds as th  # noqa: E402

from performance import coupled, figures, kernels, mach_cost, user_runs  # noqa: E402
from performance.bench import run_bench  # noqa: E402
from performance.notes import parameters_and_notes  # noqa: E402
from performance.user_tables import user_tables  # noqa: E402

TITLE = "Performance: memory bandwidth, LB kernels, scenes and DEM throughput"
REFERENCE = {
    "description": "Measured throughput of the solver's kernels against the machine's measured "
                   "memory bandwidth (roofline), of structured and coupled scenes against the "
                   "periodic kernel, and of the DEM engine against the targets of the performance "
                   "issue; split of a coupled step into its parts. Timings are reported, never judged.",
    "source": "McCalpin, STREAM benchmark (Copy kernel); Williams, Waterman & Patterson, Roofline, "
              "CACM 52(4) 2009; Wellein, Zeiser, Hager & Donath, Comput. Fluids 35 (2006) (LB "
              "bytes per update); Schaefer & Turek (1996) 2D-1 geometry",
}


def body(case):
    exe, cmd, rc, data, raw = run_bench(case)
    smoke = data["mode"] == "smoke"
    folder = case.folder
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "lbde_bench.json").write_text(raw.read_text())
    threads = sorted({b["params"]["threads"] for b in data["benchmarks"] if "threads" in b["params"]})

    v_bw, bw, bw_share = kernels.bandwidth(data, threads)
    v_per, periodic, periodic_share, targets = kernels.periodic_kernels(data, threads, bw, bw_share)
    v_sweep, sweep = kernels.size_sweep(data)
    v_scenes, split, t_scenes = coupled.scene_rows(data, threads, periodic, periodic_share)
    v_dem, dem, t_dem = coupled.dem_rows(data)
    v_scaling, scaling = coupled.strong_scaling(data, threads, bw, periodic, dem)
    variants = [v_bw, v_per, kernels.isa_rows(data, data["build"]), v_sweep, *v_scenes, v_dem, v_scaling]
    targets += t_scenes + t_dem

    user_variants, user_targets = user_tables(user_runs.measure(str(case.lbde), case.work / "user_runs", case.mode))
    variants += user_variants
    targets += user_targets
    variants.append({"name": "The Mach bound's cost: the HET scene (run.max_mach = 0.1) and today's fixed step, two "
                             "`lbde run --threads 1` side by side over the same simulated time (mach_cost.py; goal of "
                             "issue 27: core-seconds at most 2 x the fixed step's)",
                     "rows": mach_cost.measure(str(case.lbde), case.work / "mach_cost", case.mode)})
    if smoke:
        for r in targets:
            r["target"] += " [smoke sizes: not the target's conditions]"
    variants.append({"name": "Targets of the issue (measured, never judged)", "rows": targets,
                     "headers": {"N": None}})
    variants.append({"name": "Determinism (bitwise comparisons of the LB state, and of the disks when coupled)",
                     "rows": [{"N": c["steps"], "steps": c["steps"], "check": c["check"],
                               "identical": c["bitwise_identical"]} for c in data["determinism"]],
                     "headers": {"N": None}})

    figures.add_figures(case, data["machine"], threads, sweep, bw, scaling, dem, split)

    # ---- thresholds: correctness only ----
    thr = [th.equal_to("lbde_bench ran to completion and wrote its JSON (1 = yes)", 1.0 if rc in (0, 1) else 0.0, 1.0),
           th.equal_to("determinism checks not bitwise identical (1 vs 2 threads, store paths)",
                       float(sum(not c["bitwise_identical"] for c in data["determinism"])), 0.0)]

    params, notes = parameters_and_notes(data, exe, cmd, smoke)
    notes.append("Error budget (issue 30; harness/budget.py): none applies. The case measures speed, not an error: "
                 "its two judged figures are a completion flag and a count of bitwise comparisons that differ, "
                 "exact outcomes with no discretization, iteration or round-off error to budget.")
    case.parameters, case.variants, case.thresholds, case.notes = params, variants, thr, notes


# ---- throughput trend against the committed baseline (baseline.json): never gating ----------
# Same-run ratios only (two measurements of one run divided, so that most of the machine's speed and
# load cancels): kernel MLUPS / roofline, scene MLUPS / periodic BGK, the HET-like lattice part /
# periodic BGK, speed-up 1 -> 2 threads. Higher is better; 10 % is about the spread of one
# ratio between runs on the shared 2-core machine.
TREND_KEYS = ("MLUPS / roofline", "/ periodic BGK", "lattice part / periodic BGK", "speed-up")


def trend_figures(result, policy):
    out = []
    for var in result["variants"]:
        for r in var["rows"]:
            label = r.get("item") or ", ".join(f"{r[k]}" for k in ("kernel", "store", "scene") if k in r)
            label += f", {r['threads']} thread(s)" if "threads" in r else f", N = {r.get('N')}"
            for k in TREND_KEYS:
                v = r.get(k)
                if isinstance(v, (int, float)) and not isinstance(v, bool) and v == v:
                    out.append(bl.figure(f"{label}: {k}", v, "higher", rel=policy.rel))
    return out


BASELINE = bl.Policy(path=HERE / "baseline.json", rel=0.10, gating=False, extract=trend_figures,
                     why="Trend of the same-run ratios only (never judged); 10 % tolerance.")
CASE = Case("performance", TITLE, REFERENCE, doc=__doc__, baseline=BASELINE, kind="performance",
            completion="lbde_bench ran to completion and wrote its JSON (1 = yes)")


if __name__ == "__main__":
    sys.exit(CASE.main(body))
