"""The ensemble report on a small campaign of synthetic runs (fake_run, analysed by analyse_run.py):
result.json holds the eight verdicts with their tally, the first screen gives it, and the case's
verdict is the pipeline's (pass), not the findings' (undecided at two seeds)."""
import math
import json

import pytest

import fake_run

SEEDS, COHESIONS, T = (2011, 2012), (0.25, 2.53), 2.0


@pytest.fixture(scope="module")
def campaign_dir(tmp_path_factory):
    import analyse_run
    work = tmp_path_factory.mktemp("camp")
    for s in SEEDS:
        for C in COHESIONS:
            tag = f"s{s}_C{C:g}_dP0.2_T{T:g}_base"
            d = fake_run.make_fake_run(work / "runs" / tag, cohesion=C, tau_c=fake_run.FAKE_TAU_C[C], t_end=T,
                                       fields=False, seed=s, pressure_share=0.9)
            meta = json.loads((d / "het_meta.json").read_text())
            meta.update(seed=s, T=T, tag=tag)
            (d / "het_meta.json").write_text(json.dumps(meta))
            (d / "analysis.json").write_text(json.dumps(analyse_run.analyse(d)))
    return work


def test_report_carries_the_verdicts_and_passes_on_the_pipeline(campaign_dir, tmp_path):
    import ensemble_report as er
    cfg = {"mode": "test", "seeds": list(SEEDS), "cohesions": list(COHESIONS), "dP": 0.2, "T": T,
           "geometry": {"l": 0.03, "H": 0.01}, "variants": {"base": []}, "studies": {},
           "bootstrap": {"resamples": 200, "seed": 1}}
    result, pngs, blocks, vs = er.build(campaign_dir, cfg)
    assert [f["key"] for f in result["findings"]] == ["a", "a2", "b", "c", "d", "e", "e'", "f"]
    assert result["verdict"] == "pass" and all(t["pass"] for t in result["thresholds"])
    assert sum(result["tally"].values()) == 8
    assert blocks[0][0] == "h2" and blocks[0][1].startswith("Findings: ") and blocks[0][1].endswith("of 8")
    assert all(f["n"] == 2 for f in result["findings"])
    assert {"pressure_share.png", "rate_tau_windows.png", "bonelli_D.png"} <= set(pngs)
    d = [f for f in result["findings"] if f["key"] == "b"][0]
    assert d["verdict"] == "undecided" and "cannot reach" in d["smallest_effect"]  # 2 seeds decide nothing


def test_cost_of_a_level_is_summed_over_the_pairs_both_ran():
    """cost_compare: sums over the (seed, cohesion) pairs present in both levels only, ratios other / base."""
    import ensemble_report as er
    runs = {"b1": {"seed": 1, "C": 0.25, "wall_time_s": 10.0, "steps": 100, "dem_steps": 1000},
            "b2": {"seed": 2, "C": 0.25, "wall_time_s": 20.0, "steps": 200, "dem_steps": 2000},
            "b3": {"seed": 3, "C": 0.25, "wall_time_s": 99.0, "steps": 999, "dem_steps": 9999},  # unpaired
            "o1": {"seed": 1, "C": 0.25, "wall_time_s": 15.0, "steps": 300, "dem_steps": 1000},
            "o2": {"seed": 2, "C": 0.25, "wall_time_s": 30.0, "steps": 600, "dem_steps": 2000}}
    c = er.cost_compare({"tags": ["b1", "b2", "b3"]}, {"tags": ["o1", "o2"]}, runs)
    assert c["pairs"] == 2
    assert c["wall"] == (30.0, 45.0, 1.5) and c["lb_steps"][2] == 3.0 and c["de_steps"][2] == 1.0
    runs["o2"]["dem_steps"] = None  # an unknown count makes the sum unknown, not smaller
    assert math.isnan(er.cost_compare({"tags": ["b1", "b2"]}, {"tags": ["o1", "o2"]}, runs)["de_steps"][2])
    assert "ratio 1.5" in er.cost_text(c, "base", "other")
