"""analysis/measure.py on a synthetic run (fake_run: the 2D-slot HET of Bonelli & Brivois 2008 with
discrete grains), with the measured pressure drop across the sample set to f dP: the drop is read over
the hole's fluid nodes only, tau uses it, the fits recover k_d / f and f tau_c within their intervals,
the fit window ends by the fixed rule, and nothing depends on the step column (the LB step may vary)."""
import csv
import math

import numpy as np
import pytest

import fake_run
from analysis import measure, rundata
from analysis.pipeline import analyse_run

K_D, TAU_C, F = 200.0, 0.002, 0.8


@pytest.fixture(scope="module")
def fake(tmp_path_factory):
    d = fake_run.make_fake_run(tmp_path_factory.mktemp("m") / "run", k_d=K_D, tau_c=TAU_C, t_end=3.0, fields=False,
                               pressure_share=F)
    run = rundata.load_run(d)
    return d, run, analyse_run(run)


def test_measured_drop_is_the_holes_and_enters_tau(fake):
    _, run, a = fake
    m = measure.measure(run, a.D)
    assert m.dps_source == "measured"
    assert np.allclose(m.dps, F * 0.2, rtol=0, atol=1e-12)  # not the +1 Pa outside, not the covered nodes' 0
    assert np.allclose(m.tau, 0.5 * a.D * F * 0.2 / a.L)    # eq. 10 with dP_s


def test_fits_recover_the_law_with_the_measured_drop(fake):
    _, run, a = fake
    m = measure.measure(run, a.D)
    assert m.line.ok and m.line.n >= 10
    assert m.line.k_d_lo < K_D / F < m.line.k_d_hi          # rate = (k_d/f)(R f dP / L - f tau_c)
    assert m.line.tau_c_lo < F * TAU_C < m.line.tau_c_hi
    assert m.power.ok and 2 / 3 <= m.power.m <= 1.5
    assert m.bonelli["ok"] and m.bonelli["k_d"] == pytest.approx(K_D / F, rel=0.2)
    assert m.spearman_rate_D > 0.8
    assert m.end_rate < 0.5 * m.peak_rate                      # the stuck wall layers: the rate falls
    assert m.lag is not None and abs(m.lag) <= 0.05 + 1e-9     # the sink takes a grain as it leaves: no lag
    # whole windows, none overlapping, from the onset
    assert np.all(m.win_t0[1:] == m.win_t1[:-1]) and m.win_t0[0] >= m.t_snap[m.onset_index]
    assert np.max(m.win_D[m.fit_mask]) / a.H <= 0.75


def test_without_pressure_columns_the_imposed_drop_is_used(tmp_path):
    d = fake_run.make_fake_run(tmp_path / "run", k_d=K_D, tau_c=TAU_C, t_end=1.0, fields=False)
    run = rundata.load_run(d)
    m = measure.measure(run, analyse_run(run).D)
    assert m.dps_source == "imposed" and np.all(m.dps == 0.2)


def _rewrite_timeseries(d, edit):
    with open(d / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        edit(r)
    with open(d / "timeseries.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def test_fit_window_stops_before_the_first_window_past_the_mach_bound(tmp_path):
    d = fake_run.make_fake_run(tmp_path / "run", k_d=K_D, tau_c=TAU_C, t_end=3.0, fields=False, pressure_share=F)
    _rewrite_timeseries(d, lambda r: r.update(max_mach=str(0.15 if float(r["time"]) > 1.0 else 0.05)))
    run = rundata.load_run(d)
    m = measure.measure(run, analyse_run(run).D)
    assert m.fit_end_reason.startswith("u/C")
    assert m.win_t1[m.fit_end] <= 1.0 + 1e-12 and m.win_t1[m.fit_end + 1] > 1.0
    assert np.all(m.win_mach[m.fit_mask] <= measure.MACH_MAX)


def test_results_do_not_depend_on_the_step_column(tmp_path):
    d = fake_run.make_fake_run(tmp_path / "run", k_d=K_D, tau_c=TAU_C, t_end=2.0, fields=False, pressure_share=F)
    run = rundata.load_run(d)
    m1 = measure.measure(run, analyse_run(run).D)
    _rewrite_timeseries(d, lambda r: r.update(step=str(int(float(r["step"])) * 3)))  # as if dt_LB were a third
    run = rundata.load_run(d)
    m2 = measure.measure(run, analyse_run(run).D)
    assert m1.line.k_d == m2.line.k_d and m1.fit_end == m2.fit_end and math.isclose(m1.lag, m2.lag)


def test_windows_span_equal_times_when_the_snapshots_crowd():
    """A Mach-bounded run takes shorter LB steps late: its snapshots (every N steps) crowd in time; the
    windows still span equal times."""
    t = np.r_[np.arange(0.0, 10.0, 0.1), np.arange(10.0, 12.0 + 1e-9, 0.01)]
    loss = t / t[-1]
    e = measure.window_edges(t, loss, 1.0, 0)
    spans = np.diff(t[e])
    w = measure.WINDOW_FRACTION * t[np.flatnonzero(loss >= measure.ACTIVE_END)[0]]
    assert np.all(spans >= w - 1e-9) and np.all(spans <= w + 0.1 + 1e-9)
    assert len(e) - 1 == pytest.approx(12.0 / w, abs=1.5)
