#!/usr/bin/python3
"""The HET campaign: its runs from a configuration (config/*.yaml), and the jobs Snakemake calls.

A campaign is a set of runs, each one `lbde run --threads 1` of validation/het/scene.toml on the
drilled sample of one seed, identified by its tag
    s<seed>_C<C/d>_dP<dP>_T<T>_<variant>
where <variant> names a list of `--set` overrides on top of scene.toml (the default configuration).
Groups of runs (configuration keys):
    main      seeds x cohesions at dP, variant `base`: the ensemble on which the findings are judged;
    studies   one choice the paper leaves open, varied one at a time: each level a variant, run on
              the study's seeds x cohesions (a level equal to `base` shares the main runs);
    grid      the same seeds at a finer lattice (grid convergence);
    regime    seeds x cohesions x several dP (the regime map of the paper's open question).
Every cohesion of a seed runs on the same packing (paired samples).

Subcommands (called by the Snakefile, also usable by hand):
    sample   --seed S --out DIR            pack and drill the sample of one seed
    run      --spec JSON --out DIR         one HET run; resumes from DIR/checkpoint.bin if a previous
                                           attempt was killed or interrupted
    progress --work DIR --config FILE...   runs done / total, the running ones and an ETA
"""
from __future__ import annotations

import argparse
import fcntl
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
HET = HERE.parent
sys.path.insert(0, str(HET))
import run_het  # noqa: E402

SCENE = HET / "scene.toml"
H_DEFAULT = 5.0e-5       # scene.toml domain.h (cost estimates only)
LAMBDA = 1.1             # scene.toml collision.lambda (cost estimates only)
NU = 1.0e-6              # scene.toml fluid.nu (cost estimates only)
# LB steps of an `lbde run` exit 3 with summary status "diverged": kept as a result (a point of a study).
DIVERGED_EXIT = 3
INTERRUPTED_EXIT = 4  # `lbde run` stopped by SIGINT/SIGTERM after writing a checkpoint


def fmt(v: float) -> str:
    return format(float(v), "g")


def run_tag(seed: int, C: float, dP: float, T: float, variant: str) -> str:
    return f"s{int(seed)}_C{fmt(C)}_dP{fmt(dP)}_T{fmt(T)}_{variant}"


def _value(v):
    """A --config value given as text (snakemake passes e.g. `grid=null`, `studies={}` as strings)."""
    if isinstance(v, str) and v.strip()[:1] in ("[", "{", "n", "N", "~") and v.strip() in ("null", "None", "~") \
            or isinstance(v, str) and v.strip()[:1] in ("[", "{"):
        import yaml
        return yaml.safe_load(v)
    return v


class Campaign:
    """The runs of a configuration (a dict as Snakemake's `config`)."""

    def __init__(self, cfg: dict):
        cfg = {k: _value(v) for k, v in cfg.items()}
        self.cfg = cfg
        self.variants = {k: list(v or []) for k, v in (cfg.get("variants") or {}).items()}
        self.variants.setdefault("base", [])
        self.runs: dict[str, dict] = {}
        self.groups: dict[str, list[str]] = {}
        seeds = [int(s) for s in cfg["seeds"]]
        cohesions = [float(c) for c in cfg["cohesions"]]
        dP, T = float(cfg["dP"]), float(cfg["T"])
        fields_seeds = set(seeds[: int(cfg.get("fields_seeds", 0))])
        self.groups["main"] = [self.add(s, C, dP, T, "base", fields=s in fields_seeds)
                               for s in seeds for C in cohesions]
        def ensemble_of(section: dict):
            """A section's seeds, cohesions and T, each defaulting to the main ensemble's."""
            return ([int(s) for s in section.get("seeds", seeds)],
                    [float(c) for c in section.get("cohesions", cohesions)], float(section.get("T", T)))

        self.studies = {}
        for name, st in (cfg.get("studies") or {}).items():
            s_seeds, s_coh, s_T = ensemble_of(st)
            levels = []
            for lv in st["levels"]:
                tags = [self.add(s, C, dP, s_T, lv["variant"]) for s in s_seeds for C in s_coh]
                levels.append({"label": str(lv["label"]), "variant": lv["variant"], "tags": tags,
                               "default": lv["variant"] == "base"})
            self.studies[name] = {"choice": st.get("choice", name), "key": st.get("key", ""),
                                  "levels": levels}
        self.grid = None
        if cfg.get("grid"):
            g = cfg["grid"]
            g_seeds, g_coh, g_T = ensemble_of(g)
            self.grid = {"levels": []}
            for lv in g["levels"]:  # a level may run a shorter T (a fine lattice over the first seconds)
                tags = [self.add(s, C, dP, float(lv.get("T", g_T)), lv["variant"]) for s in g_seeds for C in g_coh]
                self.grid["levels"].append({"label": str(lv["label"]), "variant": lv["variant"],
                                            "d_over_h": float(lv["d_over_h"]), "tags": tags})
        self.regime = None
        if cfg.get("regime"):
            r = cfg["regime"]
            r_seeds, r_coh, r_T = ensemble_of(r)
            self.regime = {"dP": [float(x) for x in r["dP"]],
                           "tags": [self.add(s, C, float(p), r_T, "base") for s in r_seeds for C in r_coh
                                    for p in r["dP"]]}

    def add(self, seed, C, dP, T, variant, fields=False) -> str:
        if variant not in self.variants:
            raise ValueError(f"campaign: variant {variant!r} is not defined under `variants`")
        tag = run_tag(seed, C, dP, T, variant)
        spec = self.runs.get(tag)
        if spec is None:
            spec = {"tag": tag, "seed": int(seed), "C": float(C), "dP": float(dP), "T": float(T),
                    "variant": variant, "sets": self.variants[variant], "fields": bool(fields),
                    "extra_sets": list(self.cfg.get("extra_sets") or [])}
            self.runs[tag] = spec
        spec["fields"] = spec["fields"] or bool(fields)
        return tag

    def lb_steps(self, tag: str) -> int:
        """LB steps of a run (cost estimate: dt = (lambda - 1/2) h^2 / (3 nu), paper 2.2)."""
        spec = self.runs[tag]
        h = H_DEFAULT
        for s in spec["sets"]:
            if s.startswith("domain.h="):
                h = float(s.split("=", 1)[1])
        return int(math.ceil(spec["T"] / ((LAMBDA - 0.5) * h * h / (3.0 * NU))))

    def runtime_minutes(self, tag: str) -> int:
        """Wall-time request of one run on a cluster: the configured cost per LB step, x 3 margin."""
        ms = float(self.cfg.get("ms_per_step", 4.0))  # per LB step of the default lattice
        return int(math.ceil(3.0 * self.planned_cost(tag) * ms / 1000.0 / 60.0)) + 10

    def planned_cost(self, tag: str) -> float:
        """LB steps x lattice nodes of a run to its T, in steps of the default lattice."""
        return self.lb_steps(tag) * (H_DEFAULT / self.h_of(tag)) ** 2

    def expected_cost(self, tag: str) -> float:
        """The scheduling prior of a run's cost (its order only, never its result): the planned cost,
        halved for a run expected to end early because its sample empties: a `base` run below the
        campaign's highest cohesion at no less than the main dP (cohesion delays erosion, paper
        section 3; a lower pressure drop loads the grains less). A study variant's effect on the
        duration is not known beforehand: it counts as a run to its T."""
        spec = self.runs[tag]
        top = max(float(s["C"]) for s in self.runs.values())
        early = spec["variant"] == "base" and spec["C"] < top and spec["dP"] >= float(self.cfg["dP"])
        return self.planned_cost(tag) * (0.5 if early else 1.0)

    def first_tags(self) -> list[str]:
        """The runs to start first (longest processing time first, in two tiers: no core idles at the
        end of the campaign while a long run started last finishes): those expected to cost more
        than the median run."""
        cost = {t: self.expected_cost(t) for t in self.runs}
        if not cost:
            return []
        c = sorted(cost.values())
        median = 0.5 * (c[(len(c) - 1) // 2] + c[len(c) // 2])
        return sorted(t for t, v in cost.items() if v > median)

    def h_of(self, tag: str) -> float:
        for s in self.runs[tag]["sets"]:
            if s.startswith("domain.h="):
                return float(s.split("=", 1)[1])
        return H_DEFAULT


# ----------------------------------------------------------------------------- jobs

def geometry(cfg_geom: dict) -> tuple[float, float]:
    return float(cfg_geom.get("l", run_het.L_BOX)), float(cfg_geom.get("H", run_het.L_BOX / 3.0))


def job_sample(lbde: str, seed: int, out: Path, l: float, H: float) -> None:
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    sample = run_het.prepare_sample(lbde, out, l, H, seed=seed)
    sample["seed"] = seed
    sample["particles_csv"] = str(out / "particles.csv")
    tmp = out / "sample.json.tmp"
    tmp.write_text(json.dumps(sample, indent=2))
    tmp.rename(out / "sample.json")


def run_sets(spec: dict, sample: dict, checkpoint_minutes: float = 0.0) -> list:
    C, dP, l = spec["C"], spec["dP"], sample["l"]
    sets = [f"dem.particles_csv={sample['particles_csv']}", f"dem.cn_over_d={-C!r}", f"dem.cs_over_d={C!r}",
            f"boundary.left.pressure={dP!r}", f"fluid.pressure={dP!r}",
            f"fluid.pressure_gradient=[{-dP / l!r}, 0.0]", f"run.time={spec['T']!r}",
            *run_het.geometry_sets(sample), "output.vtk=false"]
    if not spec.get("fields"):  # neither the final fields nor their snapshots (14 MB each at the full mode's grid)
        sets += ["output.fields_csv=false", "output.fields_csv_every=0"]
    if checkpoint_minutes:  # not part of the spec: changing it neither reruns nor stops a resume
        sets.append(f"output.checkpoint_minutes={float(checkpoint_minutes)!r}")
    return sets + list(spec.get("extra_sets") or []) + list(spec["sets"])


def status_of(out: Path) -> str | None:
    return run_het.run_status(out)


def _lbde(cmd, env, out, spec, sample, t0, lock_fd):
    """Runs lbde, a progress line every PROGRESS_EVERY s; returns (exit code, stderr). lbde inherits
    the run's lock (it keeps the folder locked if this process dies first); a SIGTERM or SIGINT to
    this process (scancel, a time limit) is passed on to lbde, which writes its checkpoint and exits 4."""
    with subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          pass_fds=(lock_fd,)) as proc:
        forward = lambda signum, frame: proc.send_signal(signum)  # noqa: E731
        old = {s: signal.signal(s, forward) for s in (signal.SIGTERM, signal.SIGINT)}
        try:
            while True:
                try:
                    proc.wait(timeout=run_het.PROGRESS_EVERY)
                    break
                except subprocess.TimeoutExpired:
                    run_het.print_progress(out, (spec["tag"], spec["T"], sample["M0"]), time.time() - t0)
            _, stderr = proc.communicate()
        finally:
            for s, h in old.items():
                signal.signal(s, h)
    return proc.returncode, stderr


def say(out: Path, line: str, err: bool = False) -> None:
    """One line of a run's job: to its stdout/stderr (the rule's log) and appended to out/job.log,
    with the time and, under Slurm, the job id. job.log keeps every attempt of the run: Snakemake
    deletes the rule's log before it starts a job, also one that a restarted campaign adopts."""
    print(line, file=sys.stderr if err else sys.stdout, flush=True)
    job = os.environ.get("SLURM_JOB_ID")
    try:
        with open(out / "job.log", "a") as f:
            f.write(time.strftime("%Y-%m-%dT%H:%M:%S ") + (f"[Slurm job {job}] " if job else "") + line + "\n")
    except OSError:
        pass


def lock_run(out: Path, tag: str) -> int:
    """An exclusive lock on the run's folder (flock on out/.run.lock), held until the run and its lbde
    have ended: a second attempt of the same run (resubmitted while the first one's lbde still writes
    its checkpoint, or started by a restarted campaign) waits for the first instead of writing beside it."""
    fd = os.open(out / ".run.lock", os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        say(out, f"[het {tag}] another attempt of this run holds {out / '.run.lock'}: waiting for it to end")
        fcntl.flock(fd, fcntl.LOCK_EX)
    return fd


def job_run(lbde: str, spec: dict, sample_json: Path, out: Path, checkpoint_minutes: float = 0.0) -> int:
    """One HET run, single-threaded; resumes from a checkpoint left by a killed/interrupted attempt.
    Writes het_meta.json (the job's output) last, so that its presence means a finished run. Holds
    the run folder's lock (lock_run) throughout."""
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    lock_fd = lock_run(out, spec["tag"])
    try:
        return _job_run(lbde, spec, sample_json, out, checkpoint_minutes, lock_fd)
    finally:
        os.close(lock_fd)


def _job_run(lbde, spec, sample_json, out, checkpoint_minutes, lock_fd) -> int:
    sample = json.loads(Path(sample_json).read_text())
    sets = run_sets(spec, sample, checkpoint_minutes)
    cmd = [lbde, "run", str(SCENE), "--out", str(out), "--quiet", "--threads", "1"]
    for s in sets:
        cmd += ["--set", s]
    # a checkpoint left by a killed (no summary, or status "running") or interrupted attempt
    resumed = (out / "checkpoint.bin").is_file() and status_of(out) not in ("ok", "diverged")
    if resumed:
        cmd.append("--resume")
        say(out, f"[het {spec['tag']}] resuming from {out / 'checkpoint.bin'}")
    else:
        say(out, f"[het {spec['tag']}] starting")
    env = dict(os.environ, OMP_NUM_THREADS="1")  # with --threads 1: one core per run
    t0 = time.time()
    rc, stderr = _lbde(cmd, env, out, spec, sample, t0, lock_fd)
    if resumed and rc == 2:  # the checkpoint belongs to another scene (the run's variant changed): start afresh
        say(out, f"[het {spec['tag']}] checkpoint refused ({stderr.strip()[-300:]}): a fresh run")
        resumed = False
        rc, stderr = _lbde(cmd[:-1], env, out, spec, sample, t0, lock_fd)
    status = status_of(out)
    if rc != 0 and not (rc == DIVERGED_EXIT and status == "diverged"):
        if rc == INTERRUPTED_EXIT:  # SIGTERM/SIGINT: scancel, a time limit, Ctrl-C; lbde wrote a checkpoint
            say(out, f"[het {spec['tag']}] interrupted (lbde exit {rc}; the next attempt resumes): "
                     f"{(stderr.strip().splitlines() or [''])[-1][:300]}", err=True)
        else:
            say(out, f"[het {spec['tag']}] lbde failed ({rc}): {stderr.strip()[-2000:]}", err=True)
        return rc or 1
    summary = json.loads((out / "summary.json").read_text())
    meta = {k: v for k, v in sample.items() if k != "packing"}
    meta["packing"] = sample.get("packing")
    meta.update({"cohesion_over_d": spec["C"], "dP": spec["dP"], "T": spec["T"], "tag": spec["tag"],
                 "seed": spec["seed"], "variant": spec["variant"], "sets": spec["sets"],
                 "status": status, "wall_time_s": float(summary.get("wall_time_s", time.time() - t0)),
                 "resumed": bool(resumed)})
    sc = summary.get("scene", {})
    meta["radius_factor"] = sc.get("coupling", {}).get("radius_factor")
    meta["h"] = sc.get("domain", {}).get("h")
    meta["local_damping"] = sc.get("dem", {}).get("local_damping", 0.0)
    tmp = out / "het_meta.json.tmp"
    tmp.write_text(json.dumps(meta, indent=2))
    tmp.rename(out / "het_meta.json")
    if status == "diverged":
        say(out, f"[het {spec['tag']}] diverged (kept as a result): {stderr.strip().splitlines()[-1][:300]}")
    else:
        say(out, f"[het {spec['tag']}] finished: {summary.get('steps')} LB steps, status {status}")
    return 0


# ----------------------------------------------------------------------------- progress

def load_config(files) -> dict:
    import yaml
    cfg: dict = {}
    for f in files:
        cfg.update(yaml.safe_load(Path(f).read_text()) or {})
    return cfg


TIMES_FILE = "campaign_times.json"  # WORK/campaign_times.json: the campaign's invocations (case.py)


def start_invocation(work: Path, mode: str, cores: int, now: float | None = None) -> None:
    """Append this invocation of the campaign to WORK/campaign_times.json: a campaign of many
    hours runs in pieces (stopped, resumed with the same command), and its wall time is the sum of
    the pieces. A file of another mode (or unreadable) starts the list afresh; a file of the former
    one-invocation form {"start": ...} becomes its first piece."""
    f = work / TIMES_FILE
    pieces: list = []
    try:
        old = json.loads(f.read_text())
        if old.get("mode") == mode:
            pieces = list(old.get("pieces") or [{"start": float(old["start"]), "cores": old.get("cores")}])
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        pieces = []
    t = time.time() if now is None else float(now)
    pieces.append({"start": t, "cores": cores})
    f.write_text(json.dumps({"start": t, "mode": mode, "cores": cores, "pieces": pieces}))


def end_invocation(work: Path, now: float | None = None) -> None:
    """The end of the invocation start_invocation appended (its Snakemake has returned)."""
    f = work / TIMES_FILE
    try:
        d = json.loads(f.read_text())
        d["pieces"][-1]["end"] = time.time() if now is None else float(now)
    except (OSError, ValueError, KeyError, IndexError, TypeError):
        return
    f.write_text(json.dumps(d))


def campaign_elapsed(work: Path) -> tuple[float | None, int]:
    """(wall time of the campaign over its invocations in s, number of invocations); (None, 0)
    without a record. Each piece counts from its start to its end, or, for a piece without one
    (killed, or the one still running while its report is written), to the last run that finished
    within it (the newest runs/*/het_meta.json before the next piece's start)."""
    try:
        d = json.loads((work / TIMES_FILE).read_text())
        pieces = d.get("pieces") or [{"start": float(d["start"])}]
        starts = [float(p["start"]) for p in pieces]
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None, 0
    metas = [m.stat().st_mtime for m in (work / "runs").glob("*/het_meta.json")]
    total = 0.0
    for i, (p, t0) in enumerate(zip(pieces, starts)):
        nxt = starts[i + 1] if i + 1 < len(starts) else math.inf
        end = p.get("end")
        if end is None:
            end = max((m for m in metas if t0 <= m < nxt), default=t0)
        total += max(0.0, min(float(end), nxt) - t0)
    return total, len(pieces)


def progress(camp: Campaign, work: Path, elapsed: float | None = None) -> str:
    """One line: runs done / total, running, and the ETA: the LB steps left at the measured cost per
    step (finished runs of this campaign, else the running ones, else the configured estimate). A
    run may end before its T (no free grain left, or diverged): the runs not yet started are expected
    to run the share of their planned steps that the finished runs ran (pessimistic early on: the
    runs expected to last longest start first); the line also gives the bound with every run to its T."""
    done = started = 0
    left_started, left_unstarted = 0.0, 0.0
    spent_steps, spent_wall = 0.0, 0.0
    ran, planned_done = 0.0, 0.0  # LB steps (x nodes) the finished runs made / had planned
    live_steps = 0.0  # LB steps (x nodes) of the unfinished runs so far
    for tag in camp.runs:
        out = work / "runs" / tag
        scale = (H_DEFAULT / camp.h_of(tag)) ** 2  # cost ~ nodes x steps
        total = camp.planned_cost(tag)
        if (out / "het_meta.json").is_file():
            done += 1
            try:
                s = json.loads((out / "summary.json").read_text())
                steps = run_het.steps_made(s)
                if steps:
                    ran += steps * scale
                    planned_done += total
                if s.get("steps") and s.get("wall_time_s"):
                    spent_steps += steps * scale
                    spent_wall += float(s["wall_time_s"])
            except (OSError, ValueError):
                pass
            continue
        row = run_het.last_row(out / "timeseries.csv")
        if row is not None:
            started += 1
            frac = min(1.0, float(row["time"]) / camp.runs[tag]["T"])
            left_started += (1.0 - frac) * total
            live_steps += frac * total
        else:
            left_unstarted += total
    cores = max(1, int(camp.cfg.get("cores", 1)))
    if spent_steps > 0:
        ms = 1000.0 * spent_wall / spent_steps
    elif elapsed and live_steps > 0:  # before the first run ends: the runs in progress (an upper bound)
        ms = 1000.0 * elapsed * cores / live_steps
    else:
        ms = float(camp.cfg.get("ms_per_step", 4.0))
    share = ran / planned_done if planned_done > 0 else 1.0
    to_min = ms / 1000.0 / cores / 60.0
    eta, bound = (left_started + share * left_unstarted) * to_min, (left_started + left_unstarted) * to_min
    n = len(camp.runs)
    el = f", elapsed {elapsed / 60:.1f} min" if elapsed is not None else ""
    expect = (f"; finished runs ran {100.0 * share:.0f} % of their planned steps, at most {bound:.1f} min with every "
              f"run to its T" if share < 1.0 else "")
    return (f"[het campaign] runs done {done}/{n} ({100.0 * done / max(1, n):.0f} %), started and unfinished {started}{el}, "
            f"ETA {eta:.1f} min ({ms:.2g} ms per LB step on {cores} core(s){expect}){slurm_progress(work)}")


def slurm_progress(work: Path, log_dir: str = "logs/slurm") -> str:
    """'; Slurm jobs: ...' from the records of the cluster profile (profiles/slurm/slurm_common.py) in
    WORK/LOG_DIR: jobs submitted, ended (an exit record or a final state in status.log), failed,
    started and not ended, queued; '' without a cluster."""
    d = work / log_dir
    if not (d / "jobs").is_dir():
        return ""
    final = {}
    try:
        for ln in (d / "status.log").read_text().splitlines():
            m = ln.split(" job ", 1)[-1].split(" ", 1)
            if len(m) == 2 and ("): success (" in m[1] or "): failed (" in m[1]):
                final[m[0]] = "failed" if "): failed (" in m[1] else "success"
    except OSError:
        pass
    n = ended = failed = started = 0
    for f in (d / "jobs").glob("*.json"):
        try:
            rec = json.loads(f.read_text())
        except (OSError, ValueError):
            continue
        n += 1
        jid = str(rec.get("jobid"))
        if jid in final or Path(rec.get("exit", "")).is_file():
            ended += 1
            failed += final.get(jid) == "failed"
        elif Path(rec.get("start", "")).is_file():
            started += 1
    return (f"; Slurm jobs: {n} submitted, {ended} ended ({failed} failed), {started} running, "
            f"{n - ended - started} queued")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    a1 = sub.add_parser("sample")
    a1.add_argument("--lbde", required=True)
    a1.add_argument("--seed", type=int, required=True)
    a1.add_argument("--l", type=float, default=run_het.L_BOX)
    a1.add_argument("--H", type=float, default=run_het.L_BOX / 3.0)
    a1.add_argument("--out", type=Path, required=True)
    a2 = sub.add_parser("run")
    a2.add_argument("--lbde", required=True)
    a2.add_argument("--spec", required=True, help="the run's JSON spec (Campaign.runs[tag])")
    a2.add_argument("--sample", type=Path, required=True)
    a2.add_argument("--out", type=Path, required=True)
    a2.add_argument("--checkpoint-minutes", type=float, default=0.0, help="wall minutes between checkpoints")
    a3 = sub.add_parser("progress")
    a3.add_argument("--work", type=Path, required=True)
    a3.add_argument("--config", nargs="+", required=True)
    a = ap.parse_args(argv)
    if a.cmd == "sample":
        job_sample(a.lbde, a.seed, a.out, a.l, a.H)
        return 0
    if a.cmd == "run":
        return job_run(a.lbde, json.loads(a.spec), a.sample, a.out, a.checkpoint_minutes)
    print(progress(Campaign(load_config(a.config)), a.work))
    return 0


if __name__ == "__main__":
    sys.exit(main())
