"""Runs as users run them: whole `lbde run` commands of coupled scenes, their periodic lattices and
their neighbours, timed through summary.json (steps per second, the coupler's step split).

Scenes
    het        the real Hole Erosion Test scene of validation/het (scene.toml): packed, drilled and
               bonded by run_het.prepare_sample (seed 2011), C/d = 1.01 N/m, dP = 0.2 Pa, every
               output off but the time series;
    het_like_yade  scenes/het_like_yade.toml: the size of YADE's HET-like LBM example (400 x 200,
               264 bonded disks of radius 5 h, radius factor 0.7, lambda 1.0, 10 DE sub-steps);
    and for each a doubly periodic BGK lattice of the same size, lambda and viscosity (the
    reference of its lattice part), run in the same session.

Measured (never judged)
    one thread and two threads alone; two `--threads 1` runs side by side (each against one
    alone); a 2-thread run while another process holds one core, against a 1-thread run beside
    the same process. Each figure is the best of REPEATS runs (full mode), taken in rounds that
    run every measurement of a scene once (measure()).
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent

SCENES = ("het", "het_like_yade")
REPEATS = {"gate": 1, "full": 3}
STEPS = {"gate": {"het": 10, "het_like_yade": 20, "periodic": 20},
         "full": {"het": 1000, "het_like_yade": 2000, "periodic": 2000}}
QUIET_OUTPUT = ["output.vtk=false", "output.fields_csv=false", "output.fields_csv_every=0",
                "output.particle_series_every=0", "output.monitor_every=1000", "output.forces_every=1000"]

PERIODIC = """[domain]
lx = {lx!r}
ly = {ly!r}
h = {h!r}
[fluid]
nu = {nu!r}
[collision]
model = "bgk"
lambda = {lam!r}
[boundary.left]
type = "periodic"
[boundary.right]
type = "periodic"
[boundary.bottom]
type = "periodic"
[boundary.top]
type = "periodic"
[run]
steps = 100
[output]
vtk = false
fields_csv = false
monitor_every = 1000
"""


def het_scene(lbde: str, work: Path) -> tuple[Path, list]:
    """The HET scene of validation/het with its packed, drilled, bonded sample."""
    sys.path.insert(0, str(ROOT / "validation" / "het"))
    import run_het  # noqa: E402
    sample_dir = work / "het_sample"
    sample_dir.mkdir(parents=True, exist_ok=True)
    info = sample_dir / "sample.json"
    if info.is_file():
        sample = json.loads(info.read_text())
    else:
        sample = run_het.prepare_sample(lbde, sample_dir.resolve(), run_het.L_BOX, run_het.L_BOX / 3.0)
        sample.pop("packing", None)
        info.write_text(json.dumps(sample))
    C, dP, l = 1.01, run_het.DP_PAPER, sample["l"]
    sets = [f"dem.particles_csv={(sample_dir / 'particles.csv').resolve()}", f"dem.cn_over_d={-C!r}",
            f"dem.cs_over_d={C!r}", f"boundary.left.pressure={dP!r}", f"fluid.pressure={dP!r}",
            f"fluid.pressure_gradient=[{-dP / l!r}, 0.0]", *run_het.geometry_sets(sample), "--unset=run.time"]
    return run_het.HERE / "scene.toml", sets


def scenes(lbde: str, work: Path) -> dict:
    """{name: (scene file, overrides)} of SCENES, outputs off."""
    work.mkdir(parents=True, exist_ok=True)
    het, het_sets = het_scene(lbde, work)
    return {"het": (het, het_sets + QUIET_OUTPUT),
            "het_like_yade": (HERE / "scenes" / "het_like_yade.toml", list(QUIET_OUTPUT))}


def periodic_scene(work: Path, name: str, summary: dict) -> Path:
    """A doubly periodic BGK lattice of the size, h, lambda and viscosity of a run's summary."""
    sc = summary["scene"]
    lat = summary["lattice"]
    text = PERIODIC.format(lx=lat["nx"] * lat["h"], ly=lat["ny"] * lat["h"], h=lat["h"], nu=sc["fluid"]["nu"],
                           lam=sc["collision"]["lambda"])
    path = work / f"periodic_{name}.toml"
    path.write_text(text)
    return path


def command(lbde, scene, sets, out, threads, steps):
    """`lbde run`; an entry "--unset=KEY" of sets is an --unset, every other one a --set."""
    cmd = [str(lbde), "run", str(scene), "--out", str(out), "--threads", str(threads), "--quiet"]
    for s in sets:
        cmd += ["--unset", s[len("--unset="):]] if s.startswith("--unset=") else ["--set", s]
    return cmd + ["--set", f"run.steps={steps}"]


def finish(proc, out: Path) -> dict:
    _, err = proc.communicate()
    if proc.returncode != 0:
        raise RuntimeError(f"lbde run exited {proc.returncode}: {err.strip()[-300:]}")
    return json.loads((out / "summary.json").read_text())


def run_once(lbde, scene, sets, out, threads, steps) -> dict:
    proc = subprocess.Popen(command(lbde, scene, sets, out, threads, steps), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    return finish(proc, out)


def best(runs: list) -> dict:
    return max(runs, key=lambda s: s["steps_per_s"])


def figures_of(s: dict) -> dict:
    """Per-step figures of one run's summary.json."""
    f = {"steps/s": s["steps_per_s"], "MLUPS": s.get("mlups", float("nan")),
         "ms per step": 1e3 / s["steps_per_s"] if s["steps_per_s"] else float("nan"),
         "threads": s["threads"]}
    ms = s.get("step_parts_ms_per_step")
    if ms:
        f.update({f"{k} ms": v for k, v in ms.items() if k != "total"})
        parts = s["step_parts_s"]
        disks = s["dem"]["particles"]
        f["DE disk-steps/s"] = disks * parts["dem_steps"] / parts["dem"] if parts["dem"] > 0 else float("nan")
        links = s.get("coupling", {}).get("links", 0)
        # The disk links' time per link (links at the end of the run: few change in these runs); with
        # two threads the links' time is the first thread's (ParticleBoundary::apply_seconds), so
        # this is wall time per link, not CPU time.
        if links:
            f["links"] = links
            f["ns per link"] = ms["links"] * 1e6 / links
    return f


def pair_run(lbde, scene, sets, outs, steps) -> list:
    """Two `--threads 1` runs started together; their summaries."""
    procs = [subprocess.Popen(command(lbde, scene, sets, o, 1, steps), stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for o in outs]
    return [finish(p, o) for p, o in zip(procs, outs)]


def beside_busy_core(lbde, scene, sets, out, threads, steps, hog_scene, hog_out) -> dict:
    """One run while another process (a 1-thread periodic run longer than it) holds one core."""
    hog = subprocess.Popen(command(lbde, hog_scene, [], hog_out, 1, 10 ** 7), stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL)
    time.sleep(0.3)
    try:
        return run_once(lbde, scene, sets, out, threads, steps)
    finally:
        hog.terminate()
        hog.wait()


def measure(lbde: str, work: Path, mode: str) -> dict:
    """Every measurement of the module; returns {"runs": [...], "side_by_side": [...], "busy": [...]}.

    The repetitions are rounds: each round runs every measurement of a scene once (alone with 1
    and 2 threads, their periodic lattices, the pair side by side, both runs beside a busy core),
    so that the runs a ratio compares are minutes apart at most, whatever the machine's load does
    meanwhile. Each figure is the best of its runs over the rounds."""
    work.mkdir(parents=True, exist_ok=True)
    reps, steps = REPEATS[mode], STEPS[mode]
    runs, side, busy = [], [], []
    for name, (scene, sets) in scenes(lbde, work).items():
        alone, periodic, pairs, beside = {1: [], 2: []}, {1: [], 2: []}, [], {1: [], 2: []}
        per_path = None
        for k in range(reps):
            for t in (1, 2):
                alone[t].append(run_once(lbde, scene, sets, work / f"{name}_t{t}_{k}", t, steps[name]))
                per_path = per_path or periodic_scene(work, name, alone[t][-1])
                periodic[t].append(run_once(lbde, per_path, [], work / f"periodic_{name}_t{t}_{k}", t,
                                            steps["periodic"]))
            pairs.append(pair_run(lbde, scene, sets, [work / f"{name}_pair{k}_{i}" for i in (0, 1)], steps[name]))
            for t in (1, 2):
                beside[t].append(beside_busy_core(lbde, scene, sets, work / f"{name}_busy_t{t}_{k}", t, steps[name],
                                                  per_path, work / f"hog_{name}_{t}_{k}"))
        for t in (1, 2):
            a, per = best(alone[t]), best(periodic[t])
            row = {"scene": name, **figures_of(a), "periodic MLUPS": per["mlups"], "/ periodic": a["mlups"] / per["mlups"]}
            if "fluid_step ms" in row:  # the lattice part: nodes / fluid-step time against the periodic lattice
                cells = a["lattice"]["nx"] * a["lattice"]["ny"]
                row["lattice part MLUPS"] = cells / (row["fluid_step ms"] * 1e-3) / 1e6
                row["lattice part / periodic"] = row["lattice part MLUPS"] / per["mlups"]
            runs.append(row)
        # Two --threads 1 runs side by side (the pair whose slower run is fastest), each against one alone.
        one = best(alone[1])["steps_per_s"]
        best_pair = max(pairs, key=lambda pair: min(s["steps_per_s"] for s in pair))
        side.append({"scene": name, "alone steps/s": one, "side by side steps/s": [s["steps_per_s"] for s in best_pair],
                     "kept": min(s["steps_per_s"] for s in best_pair) / one})
        rates = {t: best(beside[t])["steps_per_s"] for t in (1, 2)}
        busy.append({"scene": name, "1 thread steps/s": rates[1], "2 threads steps/s": rates[2],
                     "2 / 1": rates[2] / rates[1]})
    return {"runs": runs, "side_by_side": side, "busy": busy}


def main():  # by hand: user_runs.py LBDE WORK [gate|full]
    print(json.dumps(measure(sys.argv[1], Path(sys.argv[2]), sys.argv[3] if len(sys.argv) > 3 else "full"),
                     indent=1, default=lambda v: None if isinstance(v, float) and math.isnan(v) else v))


if __name__ == "__main__":
    main()
