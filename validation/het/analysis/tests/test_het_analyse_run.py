"""analyse_run.py on synthetic runs (fake_run: the 2D-slot HET law of Bonelli & Brivois 2008): times
to the levels with their censoring, the fit, the series for the bands, and an ensemble built from them."""
import json
import math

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
