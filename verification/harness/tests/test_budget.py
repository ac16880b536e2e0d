import math

from harness import budget


def test_richardson_and_gci_of_a_second_order_sequence():
    # f(h) = 1 + h^2 at h = 0.4, 0.2, 0.1: extrapolant 1, observed order 2
    f3, f2, f1 = 1.16, 1.04, 1.01
    p = math.log2((f3 - f2) / (f2 - f1))
    assert abs(p - 2.0) < 1e-12
    assert abs(budget.richardson(f1, f2, 2.0, p) - 1.0) < 1e-12
    assert abs(budget.gci(f1, f2, 2.0, p) - 1.25 * 0.03 / 1.01 / 3.0) < 1e-15


def test_tail_estimate_recovers_the_remaining_change_of_a_geometric_sequence():
    q = [2.0 - 0.5**k for k in range(8)]  # limit 2, changes halve
    rem, rate = budget.tail_estimate(q)
    assert abs(rate - 0.5) < 1e-12 and abs(rem - (2.0 - q[-1])) < 1e-12
    rem, rate = budget.tail_estimate([1.0, 1.0 + 1e-3, 1.0, 1.0 + 1e-3, 1.0])  # not contracting
    assert abs(rem - 1e-2) < 1e-12 and rate >= 1.0
    assert budget.tail_estimate([1.0, 2.0])[0] == math.inf


def test_budget_threshold_fails_when_iteration_error_exceeds_one_percent():
    b = budget.Budget()
    b.add("error N=16", 16, 1e-3, discretization=1e-3, source="analytic", iteration=5e-6)
    b.add("flux", 16, 3e-11, discretization=0.0, source="exact", iteration=2e-11, floor=1e-10)
    t = b.threshold()
    assert t["pass"] and abs(t["value"] - 0.5) < 1e-12
    b.add("error N=32", 32, 2.5e-4, discretization=2.5e-4, source="analytic", iteration=5e-6)  # 2 % of it
    t = b.threshold()
    assert not t["pass"] and abs(t["value"] - 2.0) < 1e-12
    assert b.rows[-1]["within budget"] is False and b.rows[0]["within budget"] is True
    b.add("no estimate", 64, 1e-4, discretization=1e-4, source="analytic", iteration=math.inf)
    assert not b.threshold()["pass"]


def test_steady_iteration_error_reads_summary():
    s = {"steady_check": {"iteration_error": {"estimate": 3e-9}, "iteration_error_fields": {"estimate": None}}}
    assert budget.steady_iteration_error(s) == 3e-9
    assert budget.steady_iteration_error(s, "iteration_error_fields") == math.inf
    assert budget.steady_iteration_error({}) == math.inf


def test_roundoff_threshold_skips_exact_figures_and_fails_above_one_percent():
    b = budget.Budget()
    b.add("error", 8, 1e-3, discretization=1e-3, source="analytic", iteration=0.0, roundoff=1e-13)
    b.add("inlet", 8, 8e-14, discretization=0.0, source="exact", iteration=0.0, roundoff=8e-14, floor=1e-14)
    t = b.roundoff_threshold()
    assert t["pass"] and abs(t["value"] - 1e-8) < 1e-20
    b.add("error N=16", 16, 1e-6, discretization=1e-6, source="analytic", iteration=0.0, roundoff=1e-7)
    assert not b.roundoff_threshold()["pass"]


def test_exact_figure_bounds_its_iteration_error_by_itself():
    b = budget.Budget()
    row = b.add("exact profile error", 32, 1e-12, discretization=0.0, source="exact", iteration=2.5e-11,
                roundoff=2e-13, floor=1e-11, exact=True)
    assert abs(row["iteration_error"] - 1.2e-12) < 1e-25 and row["iteration estimate (solver)"] == 2.5e-11
    assert b.threshold()["pass"]
    row = b.add("not exact", 32, 1e-12, discretization=0.0, source="exact", iteration=2.5e-11, floor=1e-11)
    assert row["iteration_error"] == 2.5e-11 and not b.threshold()["pass"]


def test_envelope_tail_estimate_bounds_an_oscillating_geometric_sequence():
    # q_k = 1 + 0.5^k cos(2 pi k / 3): the changes oscillate in sign and size, the envelope halves
    q = [1.0 + 0.5**k * math.cos(2 * math.pi * k / 3) for k in range(12)]
    rem, rate = budget.envelope_tail_estimate(q)
    assert 0 < rate < 1 and rem >= abs(1.0 - q[-1])
    assert budget.envelope_tail_estimate(q[:5])[0] == math.inf  # fewer than three groups


def test_transient_rows_say_so_and_stay_out_of_the_iteration_threshold():
    b = budget.Budget()
    row = b.add("dt error", 4, 1e-4, discretization=1e-4, source="analytic", iteration=None, roundoff=1e-14)
    assert row["iteration_error"] == budget.TRANSIENT and not b.steady_rows()
    assert "n/a" in b.variant()["name"]
    b.add("bound", None, 0.5, discretization=0.0, source="exact", iteration="n/a: closed form")
    assert len(b.rows) == 2 and not b.steady_rows()
    assert b.roundoff_threshold()["pass"]
    row = b.add("conserved", 4, 3e-15, discretization=0.0, source="exact", iteration=None, double_floor=2.2e-15)
    assert abs(row["figure / double floor"] - 3e-15 / 2.2e-15) < 1e-12
    b.add("steady", 8, 1e-3, discretization=1e-3, source="analytic", iteration=2e-5)
    t = b.threshold()
    assert not t["pass"] and "over 1 figures" in t["name"] and abs(t["value"] - 2.0) < 1e-12


def test_measured_iteration_error_judged_against_the_allowance_and_the_estimate():
    b = budget.Budget()
    b.add("torque N=5", 5, 1.0, discretization=1e-2, source="Richardson", iteration=5e-7, measured=5e-7)
    b.add("torque N=10", 10, 1.0, discretization=3e-3, source="Richardson", iteration=2e-8, measured=1e-14)
    b.add("torque N=20", 20, 1.0, discretization=1e-3, source="Richardson", iteration=1e-8)  # not carried
    assert len(b.measured_rows()) == 2
    m, e = b.measured_threshold(), b.estimate_threshold()
    assert m["pass"] and abs(m["value"] - 5e-3) < 1e-15
    assert e["pass"] and abs(e["value"] - 1.0) < 1e-12  # N=10's change is round-off: its ratio not judged
    assert b.rows[1]["estimate / measured"] is None
    # a run that had not settled: its change over the extra steps is 2 % of its discretization error
    b.add("torque N=40", 40, 1.0, discretization=2.5e-4, source="GCI", iteration=1e-8, measured=5e-6)
    assert not b.measured_threshold()["pass"]
    assert not b.estimate_threshold()["pass"]  # the estimate understated that change 500x
    assert abs(b.estimate_threshold()["value"] - 2e-3) < 1e-15


def test_carried_settings_double_the_steps_of_a_steady_run():
    class Run:
        summary = {"steps": 3500}
    s, unsets = budget.carried_settings(Run(), {"run": {"steady_tol": 1e-8, "check_every": 500}},
                                        {"domain.nx": 40, "run.steady_quantity": "torque", "run.steady_tol": 1e-8})
    assert s == {"domain.nx": 40, "run.steps": 2 * 3500}
    assert set(unsets) == {"run.steady_tol", "run.check_every"}
