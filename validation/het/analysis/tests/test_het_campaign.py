"""The campaign's runs from its configurations (workflow/campaign.py), and the regime map's collapse
score (ensemble_report.py), without the solver."""
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

WF = Path(__file__).resolve().parents[2] / "workflow"
sys.path.insert(0, str(WF))
import campaign  # noqa: E402


def camp(name):
    return campaign.Campaign(campaign.load_config([WF / "config" / name]))


def test_default_is_paired_seeds_by_cohesions_at_the_papers_dp():
    c = camp("default.yaml")
    main = [c.runs[t] for t in c.groups["main"]]
    assert len({r["seed"] for r in main}) >= 4 and len({r["C"] for r in main}) == 3
    assert {r["dP"] for r in main} == {0.2} and all(r["variant"] == "base" and r["sets"] == [] for r in main)
    # paired: every cohesion on every seed (one packing per seed, the sample rule's)
    assert {(r["seed"], r["C"]) for r in main} == {(s, C) for s in {r["seed"] for r in main}
                                                   for C in {r["C"] for r in main}}


def test_default_is_the_main_ensemble_alone_and_full_has_the_damping_study():
    """The default mode (ci/report, 12-minute budget) runs the main ensemble only; the damping study,
    the one choice the verdict hinges on most, is in the full mode with its default level shared."""
    c = camp("default.yaml")
    assert not c.studies and not c.grid and not c.regime
    assert set(c.runs) == set(c.groups["main"])
    full = camp("full.yaml")
    levels = full.studies["damping"]["levels"]
    assert any(lv["default"] for lv in levels)
    assert {tuple(full.runs[lv["tags"][0]]["sets"]) for lv in levels if not lv["default"]} == {("dem.local_damping=0.2",)}


def test_full_has_ten_seeds_studies_sharing_their_default_level_grid_and_regime():
    c = camp("full.yaml")
    assert len({c.runs[t]["seed"] for t in c.groups["main"]}) >= 10
    for name, st in c.studies.items():
        base = [lv for lv in st["levels"] if lv["default"]]
        assert len(base) == 1, name                      # one level is the default configuration ...
        shared = set(c.groups["main"]) | set(c.regime["tags"])
        assert set(base[0]["tags"]) <= shared, name   # ... and reuses runs of the main ensemble or the regime map
        others = [lv for lv in st["levels"] if not lv["default"]]
        assert others and all(c.runs[lv["tags"][0]]["sets"] for lv in others), name
    assert {"damping", "radius_factor", "wall_bonds", "bond_gap", "de_safety"} <= set(c.studies)
    assert len(c.studies["radius_factor"]["levels"]) == 4
    assert c.grid and c.h_of(c.grid["levels"][-1]["tags"][0]) < c.h_of(c.grid["levels"][0]["tags"][0])
    assert len(c.regime["dP"]) >= 4 and min(c.regime["dP"]) >= 0.1 and max(c.regime["dP"]) <= 0.8
    assert len(set(c.runs)) == len(c.runs)


def test_runs_expected_to_last_longest_start_first():
    """Longest processing time first: the highest cohesion's runs and the study variants (expected to
    run to T) before the runs expected to empty early; an ensemble of equal runs has no first tier."""
    c = camp("default.yaml")
    first = set(c.first_tags())
    top = max(r["C"] for r in c.runs.values())
    expected = {t for t, r in c.runs.items() if r["variant"] != "base" or r["C"] == top}
    assert first == expected and 0 < len(first) < len(c.runs)
    assert min(c.expected_cost(t) for t in first) > max(c.expected_cost(t) for t in set(c.runs) - first)
    full = camp("full.yaml")  # a finer grid costs (h0/h)^4: steps and nodes
    fine = full.grid["levels"][-1]["tags"][0]
    assert full.planned_cost(fine) > full.planned_cost(full.grid["levels"][0]["tags"][0]) and fine in full.first_tags()
    cfg = campaign.load_config([WF / "config" / "default.yaml"])
    cfg.update(cohesions=[1.01], studies=None)
    assert campaign.Campaign(cfg).first_tags() == []


def test_snakemake_schedules_the_first_runs_with_priority(tmp_path):
    """The Snakefile runs Campaign.first_tags through rule run_first (priority 1), the rest through
    rule run, and every sample before them (priority 2): a dry run of the default campaign."""
    r = subprocess.run(["/usr/bin/python3", "-m", "snakemake", "-s", str(WF / "Snakefile"), "--directory",
                        str(tmp_path), "--configfile", str(WF / "config" / "default.yaml"), "--config",
                        "lbde=/bin/true", f"reports={tmp_path / 'rep'}", "-n", "--cores", "2"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    jobs = {}
    for block in r.stdout.split("\nrule ")[1:]:
        name = block.split(":", 1)[0]
        tag = next((ln.split("tag=", 1)[1].strip() for ln in block.splitlines() if "wildcards: tag=" in ln), None)
        prio = next((ln.split(":", 1)[1].strip() for ln in block.splitlines() if ln.strip().startswith("priority:")), "0")
        jobs.setdefault(name, []).append((tag, prio))
    c = camp("default.yaml")
    assert sorted(t for t, _ in jobs["run_first"]) == c.first_tags() and {p for _, p in jobs["run_first"]} == {"1"}
    assert sorted(t for t, _ in jobs["run"]) == sorted(set(c.runs) - set(c.first_tags()))
    assert {p for _, p in jobs["sample"]} == {"2"}


def test_unknown_variant_is_refused_and_text_values_are_read():
    cfg = campaign.load_config([WF / "config" / "smoke.yaml"])
    cfg["studies"] = {"x": {"levels": [{"label": "a", "variant": "nope"}]}}
    with pytest.raises(ValueError, match="nope"):
        campaign.Campaign(cfg)
    cfg = campaign.load_config([WF / "config" / "smoke.yaml"])
    cfg.update(studies="null", grid="null", regime="null", seeds="[2011]")
    c = campaign.Campaign(cfg)
    assert len(c.runs) == len(cfg["cohesions"]) and not c.studies and c.grid is None


def test_lb_steps_follow_the_lattice_step():
    c = camp("full.yaml")
    base = c.grid["levels"][0]["tags"][0]
    fine = c.grid["levels"][1]["tags"][0]  # same T as the default level
    dt = (1.1 - 0.5) * 5e-5 ** 2 / 3e-6  # dt = (lambda - 1/2) h^2 / (3 nu), paper 2.2
    assert c.lb_steps(base) == int(np.ceil(c.runs[base]["T"] / dt))
    assert c.lb_steps(fine) / c.lb_steps(base) == pytest.approx((5e-5 / c.h_of(fine)) ** 2, rel=1e-3)


def test_collapse_score_prefers_the_loading_that_holds_every_cohesion():
    import ensemble_report as er
    rng = np.random.default_rng(0)
    recs = []
    for C in (0.25, 1.01, 2.53):
        tau = rng.uniform(0.01, 0.05, 40)
        load = tau / C                       # the rate depends on tau / C only
        rate = 3.0 * load * (1 + 0.02 * rng.normal(size=tau.size))
        recs.append({"snap": {"tau": list(tau), "x": list(load), "rate": list(rate), "D_over_H": [0.3] * 40}})
    good, n = er.collapse_score(recs, "x")
    bad, _ = er.collapse_score(recs, "tau")
    assert n == 120 and good > 0.95 and bad < good - 0.3


def test_progress_counts_finished_runs_and_extrapolates_the_eta(tmp_path):
    import json
    cfg = campaign.load_config([WF / "config" / "default.yaml"])
    cfg.update(seeds=[1], cohesions=[0.25, 1.01], T=1.0, cores=2, studies={})  # two runs
    c = campaign.Campaign(cfg)
    done, running = sorted(c.runs)
    n = c.lb_steps(done)
    d = tmp_path / "runs" / done
    d.mkdir(parents=True)
    (d / "het_meta.json").write_text("{}")
    (d / "summary.json").write_text(json.dumps({"steps": n, "wall_time_s": n * 2e-3}))  # 2 ms per step
    r = tmp_path / "runs" / running
    r.mkdir(parents=True)
    (r / "timeseries.csv").write_text("step,time,removed_mass\n0,0,0\n100,0.25,0\n")  # a quarter done
    line = campaign.progress(c, tmp_path, elapsed=60.0)
    assert "runs done 1/2" in line and "started and unfinished 1" in line
    eta_min = 0.75 * n * 2e-3 / 2 / 60  # three quarters of a run left, 2 ms per step, two cores
    assert f"ETA {eta_min:.1f} min" in line and "2 ms per LB step" in line


def test_progress_expects_unstarted_runs_to_end_as_early_as_the_finished_ones(tmp_path):
    # runs end before T (no free grain left, diverged): the ETA of the runs not yet started scales with
    # the share of their planned steps that the finished runs made, and the line also gives the bound
    import json
    cfg = campaign.load_config([WF / "config" / "default.yaml"])
    cfg.update(seeds=[1, 2], cohesions=[0.25, 1.01], T=1.0, cores=2, studies={})  # four runs
    c = campaign.Campaign(cfg)
    tags = sorted(c.runs)
    n = c.lb_steps(tags[0])
    for tag, summary in ((tags[0], {"steps": n // 2, "wall_time_s": n // 2 * 2e-3, "emptied": True}),
                         (tags[1], {"status": "diverged", "failure": {"step": n // 2}})):
        d = tmp_path / "runs" / tag
        d.mkdir(parents=True)
        (d / "het_meta.json").write_text("{}")
        (d / "summary.json").write_text(json.dumps(summary))
    line = campaign.progress(c, tmp_path, elapsed=60.0)
    eta_min = 2 * 0.5 * n * 2e-3 / 2 / 60   # two runs left, each expected to make half its steps
    bound = 2 * n * 2e-3 / 2 / 60
    assert f"ETA {eta_min:.1f} min" in line and "ran 50 % of their planned steps" in line, line
    assert f"at most {bound:.1f} min" in line, line


def test_campaign_elapsed_sums_its_invocations(tmp_path):
    """A campaign run in pieces (stopped, resumed): its wall time is the sum of the pieces; a piece
    without an end (killed) counts to the last run that finished in it; another mode starts afresh."""
    import json
    import os
    assert campaign.campaign_elapsed(tmp_path) == (None, 0)
    # the former one-invocation record, whose campaign was killed: its last run finished at 1300
    (tmp_path / campaign.TIMES_FILE).write_text(json.dumps({"start": 1000.0, "mode": "full", "cores": 2}))
    runs = tmp_path / "runs"
    for tag, t in (("a", 1200.0), ("b", 1300.0), ("c", 5600.0)):
        (runs / tag).mkdir(parents=True)
        (runs / tag / "het_meta.json").write_text("{}")
        os.utime(runs / tag / "het_meta.json", (t, t))
    assert campaign.campaign_elapsed(tmp_path) == (5600.0 - 1000.0, 1)  # one piece: to its newest run
    campaign.start_invocation(tmp_path, "full", 2, now=5000.0)
    assert campaign.campaign_elapsed(tmp_path) == (300.0 + 600.0, 2)  # the second piece runs: to run c
    campaign.end_invocation(tmp_path, now=5900.0)
    assert campaign.campaign_elapsed(tmp_path) == (300.0 + 900.0, 2)
    d = json.loads((tmp_path / campaign.TIMES_FILE).read_text())
    assert d["mode"] == "full" and d["start"] == 5000.0 and [p["start"] for p in d["pieces"]] == [1000.0, 5000.0]
    campaign.start_invocation(tmp_path, "reduced", 2, now=7000.0)  # another mode: a new campaign
    campaign.end_invocation(tmp_path, now=7010.0)
    assert campaign.campaign_elapsed(tmp_path) == (10.0, 1)


def test_runs_without_fields_write_no_field_snapshots():
    """Only the fields_seeds' main runs write fields: the others set off both the final fields and the
    scene's snapshots (output.fields_csv_every; 14 MB each at the full mode's grid, ~0.2-1 GB per
    run, which filled a disk in the 246-run full campaign)."""
    c = camp("full.yaml")
    sample = {"l": 0.03, "H": 0.01, "r_max": 3.3e-4, "particles_csv": "p.csv", "x_in": 0.005, "x_out": 0.025}
    with_fields = [t for t in c.runs if c.runs[t]["fields"]]
    without = [t for t in c.runs if not c.runs[t]["fields"]]
    assert with_fields and without
    sets_off = campaign.run_sets(c.runs[without[0]], sample)
    sets_on = campaign.run_sets(c.runs[with_fields[0]], sample)
    assert "output.fields_csv=false" in sets_off and "output.fields_csv_every=0" in sets_off
    assert not any(s.startswith("output.fields_csv") for s in sets_on)
