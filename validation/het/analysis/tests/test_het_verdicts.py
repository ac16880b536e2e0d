"""The verdicts of analysis/verdicts.py on synthetic run records with known answers (issue 26, item 5):
each finding built true, false or undecidable comes out as built; a round-off change of M0 changes
no verdict; the exact tools against textbook values; censored, missing and diverged runs counted as
the criteria say."""
import copy
import math

import numpy as np
import pytest

import fake_records as fr
from analysis import verdicts as V

BOOT = {"resamples": 300, "seed": 1}


def verdict_map(records):
    return {v.key: v.verdict for v in V.judge(records, BOOT)}


@pytest.mark.parametrize("build, expected", [(fr.ensemble_true, V.REPRODUCED), (fr.ensemble_false, V.NOT_REPRODUCED),
                                             (fr.ensemble_undecided, V.UNDECIDED)])
def test_every_finding_comes_out_as_built(build, expected):
    got = verdict_map(build())
    assert set(got) == set(V.KEYS)
    assert got == {k: expected for k in V.KEYS}


def test_round_off_of_m0_changes_no_verdict():
    """An emptied sample: Me = M0 up to the last bit of either sum (numpy's M0 against the solver's
    running sum): Me/M0 = 1 - 2e-16 or 1 + 2e-16 gives the same verdicts."""
    for build in (fr.ensemble_true, fr.ensemble_false, fr.ensemble_undecided):
        base = verdict_map(build())
        for eps in (-2e-16, 2e-16, -1e-12):
            recs = build(m0=fr.M0 * (1 + eps)) if build is fr.ensemble_true else build()
            for r in recs:
                r["judge"]["fraction_T"] *= 1 + eps
            assert verdict_map(recs) == base
    full = fr.ensemble_true()
    for r in full:  # every sample emptied: Me/M0 = 1 (+- round-off), no residue
        r["judge"]["fraction_T"] = 1.0 + 1e-16 * (r["seed"] % 3 - 1)
        r["judge"]["residue_on_walls"] = False
    got = verdict_map(full)
    assert got["a"] == V.REPRODUCED and got["a2"] == V.NOT_REPRODUCED


def test_clopper_pearson_and_sign_test_values():
    # all n successes: the lower bound is alpha^(1/n) (Clopper & Pearson 1934)
    assert V.cp_lower(6, 6) == pytest.approx(0.05 ** (1 / 6), rel=1e-9)
    assert V.cp_upper(0, 6) == pytest.approx(1 - 0.05 ** (1 / 6), rel=1e-9)
    assert V.sign_p(4, 4) == pytest.approx(0.0625)      # the 4 of 4 seeds
    assert V.sign_p(6, 6) == pytest.approx(1 / 64)      # default mode: p = 0.016
    assert V.sign_min_k(6) == 6 and V.sign_min_k(4) is None and V.sign_min_k(20) == 15
    assert V.cp_min_k(6) == 6 and V.cp_min_k(20) == 15


def test_median_interval_coverage():
    med, lo, hi, cov = V.median_interval([5, 1, 4, 2, 3, 6])
    assert (lo, hi) == (1, 6) and cov == pytest.approx(1 - 2 / 64)
    med, lo, hi, cov = V.median_interval(list(range(20)))
    assert cov >= 0.95 and (lo, hi) == (5, 14)  # [x_(6), x_(15)], coverage 0.9586
    # a missing fit enters as +inf: the upper end leaves [2/3, 3/2]
    _, lo, hi, _ = V.median_interval([1, 1, 1, 1, 1, math.inf])
    assert hi == math.inf


def test_later_sign_with_censoring():
    obs = lambda t, c=False: {"bound": t, "censored": c}  # noqa: E731
    assert V.later_sign(obs(5), obs(7)) == 1
    assert V.later_sign(obs(7), obs(5)) == -1
    assert V.later_sign(obs(5), obs(40, True)) == 1     # higher censored, lower observed: later
    assert V.later_sign(obs(40, True), obs(5)) == -1    # lower censored, higher observed: earlier
    assert V.later_sign(obs(40, True), obs(40, True)) is None
    assert V.later_sign(obs(5), obs(5)) is None


def test_censored_and_diverged_runs_are_not_evidence_of_a_limit():
    recs = fr.ensemble_true()
    for r in recs:
        if r["C"] == 2.53:  # below 0.9 at T: still eroding over the last quarter, or diverged
            r["judge"]["fraction_T"] = 0.5
            r["judge"]["left_last_quarter"] = r["seed"] % 2 == 0
            r["status"] = "ok" if r["seed"] % 2 == 0 else "diverged"
    v = {x.key: x for x in V.judge(recs, BOOT)}
    assert v["a"].verdict == V.UNDECIDED
    part = [p for p in v["a"].parts if p["C"] == 2.53][0]
    assert part["successes"] == 0 and part["censored"] == 6
    for r in recs:  # the same runs, stopped eroding: limited
        if r["C"] == 2.53:
            r["status"], r["judge"]["left_last_quarter"] = "ok", False
    assert V.finding_a(V.Records(recs)).verdict == V.NOT_REPRODUCED


def test_a_run_without_a_fit_counts_against_d_and_e_and_never_vanishes():
    recs = fr.ensemble_true()
    bad = [r for r in recs if r["seed"] == 2013 and r["C"] == 2.53][0]
    bad["judge"]["power"] = {"ok": False, "m": None}
    bad["judge"]["line"] = {"ok": False, "k_d": None, "tau_c": None}
    v = {x.key: x for x in V.judge(recs, BOOT)}
    assert v["d"].verdict == V.UNDECIDED and v["e"].verdict == V.UNDECIDED and v["e'"].verdict == V.UNDECIDED
    assert v["d"].n == 6 and v["e"].n == 6
    assert any(p.get("missing") == 1 for p in v["e"].parts)
    bad["judge"]["line"] = {"ok": True, "k_d": -5.0, "tau_c": 0.01}  # a non-positive slope: the same
    assert V.finding_e(V.Records(recs)).verdict == V.UNDECIDED


def test_a_seed_counts_once_and_c_fails_on_one_cohesion():
    recs = fr.ensemble_true()
    assert V.Records(recs + copy.deepcopy(recs)).seeds == V.Records(recs).seeds  # duplicates: one seed
    for r in recs:
        if r["C"] == 1.01:
            r["judge"]["spearman_rate_D"] = -0.3  # one cohesion failing in every seed fails (c)
    assert V.finding_c(V.Records(recs)).verdict == V.NOT_REPRODUCED


def test_two_cohesions_cannot_carry_b_for_a_pair_they_lack():
    recs = [r for r in fr.ensemble_true() if r["C"] != 1.01]
    v = V.finding_b(V.Records(recs), BOOT)
    assert len(v.parts) == 1 and v.verdict == V.REPRODUCED
    assert len(V.finding_e(V.Records(recs)).parts) == 1


def test_collapse_score_is_one_on_one_curve_and_low_on_noise():
    x = np.linspace(1, 10, 40)
    assert V.collapse_score(x, 3 * x) > 0.95  # 8 bins of a straight line: eta^2 about 1 - 1/64
    rng = np.random.default_rng(0)
    assert V.collapse_score(x, np.exp(rng.normal(size=40))) < 0.5
