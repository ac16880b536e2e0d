"""analyse_run.py on synthetic runs (fake_run: the 2D-slot HET law of Bonelli & Brivois 2008): times
to the levels with their censoring, the fit, the series for the bands, and an ensemble built from them."""
import json
import math

import numpy as np

import pytest

import analyse_run
from analysis import ensemble, stats
from fake_run import make_fake_run


def _run(tmp_path, name, T=3.0, **kw):
    p = make_fake_run(tmp_path / name, t_end=T, **kw)
    m = json.loads((p / "het_meta.json").read_text())
    m.update(T=T, seed=kw.get("seed", 7), tag=name)
    (p / "het_meta.json").write_text(json.dumps(m))
    return analyse_run.analyse(p)


def test_eroding_run_reaches_both_levels_and_fits_the_law(tmp_path):
    a = _run(tmp_path, "fast", k_d=200.0)
    assert not a["t25"]["censored"] and not a["t50"]["censored"]
    assert a["t25"]["value"] < a["t50"]["value"] < 3.0
    assert a["fit_ok"] and a["k_d"] > 0 and a["r2"] > 0.5
    assert len(a["series"]["t"]) == analyse_run.GRID_POINTS and len(a["series"]["fraction"]) == analyse_run.GRID_POINTS
    assert a["max_mach"] > 0 and a["max_reynolds"] > 0
    json.dumps(a, allow_nan=False)  # analysis.json holds no NaN


def test_a_level_not_reached_is_censored_at_the_end_of_the_record(tmp_path):
    slow = _run(tmp_path, "slow", k_d=5.0)                 # far slower erosion: 0.5 not reached in 3 s
    assert slow["t50"]["censored"] and slow["t50"]["value"] is None
    assert slow["t50"]["bound"] == pytest.approx(slow["t_end"])
    none = _run(tmp_path, "none", tau_c=1.0)               # tau_c above tau: nothing erodes
    assert none["t25"]["censored"] and none["final_fraction"] == 0.0 and not none["fit_ok"]


def test_ensemble_of_synthetic_runs_judges_the_delay(tmp_path):
    recs = []
    for s in (1, 2, 3):
        for C, k in ((0.25, 200.0), (1.01, 60.0)):          # the higher cohesion erodes more slowly: later
            r = _run(tmp_path, f"s{s}_C{C}", k_d=k, seed=s, cohesion=C)
            r["seed"] = s
            recs.append(r)
    e = ensemble.Ensemble(recs, resamples=300)
    b = e.finding_b()
    assert b.ci.value > 0.5 and b.verdict in (stats.REPRODUCED, stats.UNDECIDED)
    assert math.isfinite(e.quantity("t25", 0.25)["mean"])


def _cut_as_emptied(src, dst, t_cut):
    """A copy of run src as `lbde run` with run.stop_when_empty would leave it had its last free grain
    left at t_cut: every record ends there, summary.json says emptied."""
    import shutil
    shutil.copytree(src, dst)
    for name in ("timeseries.csv", "particles_series.csv"):
        lines = (dst / name).read_text().splitlines()
        col = lines[0].split(",").index("time")
        (dst / name).write_text("\n".join([lines[0]] + [ln for ln in lines[1:]
                                                        if float(ln.split(",")[col]) <= t_cut + 1e-12]) + "\n")
    s = json.loads((dst / "summary.json").read_text())
    s.update(emptied=True, time=t_cut, steps=int(round(t_cut / s["dt"])))
    (dst / "summary.json").write_text(json.dumps(s))
    return dst


def test_emptied_run_reads_as_the_run_to_T(tmp_path):
    """A run stopped as emptied (run.stop_when_empty) gives every erosion quantity of the same run
    carried on to T: Me stays at its value once nothing is left to erode (rundata.continue_emptied)."""
    full_dir = make_fake_run(tmp_path / "full", t_end=3.0, k_d=400.0)
    m = json.loads((full_dir / "het_meta.json").read_text())
    m.update(T=3.0, seed=7, tag="full")
    (full_dir / "het_meta.json").write_text(json.dumps(m))
    rem = (full_dir / "removed.csv").read_text().splitlines()
    t_last = float(rem[-1].split(",")[1])  # the last grain the flow takes
    assert t_last < 2.0
    cut_dir = _cut_as_emptied(full_dir, tmp_path / "cut", t_last + 0.1)
    full, cut = analyse_run.analyse(full_dir), analyse_run.analyse(cut_dir)
    assert cut["emptied_at"] == pytest.approx(t_last + 0.1) and full["emptied_at"] is None
    assert cut["t_end"] == full["t_end"] == pytest.approx(3.0)
    for key in ("t25", "t50"):
        assert cut[key] == full[key]
    for key in ("final_fraction", "peak_rate", "end_rate_ratio", "window"):
        assert cut[key] == pytest.approx(full[key], rel=1e-12, abs=1e-15), key
    assert cut["series"]["fraction"] == full["series"]["fraction"]
    assert cut["max_mach"] == full["max_mach"]  # the flow columns count where they were simulated only
    json.dumps(cut, allow_nan=False)


def test_emptied_adaptive_run_continues_in_time():
    """With an adaptive LB step (run.max_mach) time is not step x dt: the continuation to T starts at the
    last row's time and goes on at the final step (summary dt), never back in time."""
    from analysis.rundata import continue_emptied
    ts = {"step": [0.0, 20.0, 40.0], "time": [0.0, 0.01, 0.015], "removed_mass": [0.0, 0.1, 0.3],
          "max_mach": [0.0, 0.05, 0.09]}
    out = continue_emptied(ts, {"emptied": True, "dt": 2.5e-4}, 0.02)
    t = np.asarray(out["time"])
    assert np.all(np.diff(t) > 0)
    assert t[3] == pytest.approx(0.015 + 20 * 2.5e-4)
    assert t[-1] == pytest.approx(0.02)
    assert np.all(np.asarray(out["removed_mass"])[3:] == 0.3)
    assert np.all(np.isnan(np.asarray(out["max_mach"])[3:]))


def test_wall_time_from_the_job_when_the_summary_has_none(tmp_path):
    """A diverged run of an older lbde wrote no wall_time_s: the campaign's job time (het_meta.json)
    counts instead, so the report's measured time includes it; the solver's own wins when present."""
    p = make_fake_run(tmp_path / "r", t_end=3.0, k_d=200.0)
    m = json.loads((p / "het_meta.json").read_text())
    m.update(T=3.0, seed=7, tag="r", wall_time_s=87.5)
    (p / "het_meta.json").write_text(json.dumps(m))
    assert analyse_run.analyse(p)["wall_time_s"] == 12.5  # summary.json's (fake_run)
    s = json.loads((p / "summary.json").read_text())
    del s["wall_time_s"]
    (p / "summary.json").write_text(json.dumps(s))
    assert analyse_run.analyse(p)["wall_time_s"] == 87.5


def test_a_diverged_run_counts_the_steps_it_made(tmp_path):
    """A diverged run's summary.json has no steps count, only the step it diverged at: that is the
    run's LB steps (the report's performance table and ms per step), never None."""
    p = make_fake_run(tmp_path / "r", t_end=3.0, k_d=200.0)
    m = json.loads((p / "het_meta.json").read_text())
    m.update(T=3.0, seed=7, tag="r")
    (p / "het_meta.json").write_text(json.dumps(m))
    s = json.loads((p / "summary.json").read_text())
    steps = s.pop("steps")
    s.update(status="diverged", failure={"step": steps // 2, "kind": "node"})
    (p / "summary.json").write_text(json.dumps(s))
    out = analyse_run.analyse(p)
    assert out["steps"] == steps // 2
    assert out["ms_per_step"] == pytest.approx(1000.0 * 12.5 / (steps // 2))
