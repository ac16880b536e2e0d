"""validation/het/report.py end to end on synthetic run directories."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import report as het_report

from fake_run import FAKE_TAU_C, PAPER_COHESIONS, make_fake_run, make_fake_set

REPORT = Path(het_report.__file__).resolve()
SCHEMA = {"case", "title", "kind", "reference", "parameters", "variants", "thresholds", "verdict",
          "figures", "mode", "generated"}


@pytest.fixture(scope="module")
def good_report(tmp_path_factory):
    root = tmp_path_factory.mktemp("het_good")
    runs = make_fake_set(root / "runs", d_mean=2.53e-4)
    rc = het_report.main(["--runs", *map(str, runs), "--reports", str(root / "reports"), "--mode", "full"])
    return rc, root / "reports" / "validation" / "het"


@pytest.fixture(scope="module")
def failing_report(tmp_path_factory):
    """Nothing erodes at the paper's dP; an extra dP sweep erodes from dP = 0.5 Pa on."""
    root = tmp_path_factory.mktemp("het_fail")
    runs = [make_fake_run(root / "runs" / f"C{c:g}", cohesion=c, tau_c=0.02, t_end=1.0, fields=(c == 0.25))
            for c in PAPER_COHESIONS]
    extra = [make_fake_run(root / "sweep" / f"dP{dp:g}", cohesion=0.25, tau_c=0.02, dP=dp, t_end=1.0,
                           fields=False) for dp in (0.2, 0.3, 0.5, 1.0)]
    cmd = [sys.executable, str(REPORT), "--runs", *map(str, runs), "--extra-runs", *map(str, extra),
           "--reports", str(root / "reports"), "--mode", "reduced"]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    return proc, root / "reports" / "validation" / "het"


def test_good_set_passes_and_writes_the_schema(good_report):
    rc, folder = good_report
    assert rc == 0
    data = json.loads((folder / "result.json").read_text())
    assert set(data) == SCHEMA | {"findings", "tally"}
    assert data["kind"] == "validation" and data["case"] == "het" and data["mode"] == "full"
    assert data["verdict"] == "pass"  # the pipeline worked; the findings never gate
    assert [t["name"][:8] for t in data["thresholds"]] == ["pipeline", "pipeline"]
    assert all(set(t) == {"name", "value", "limit", "pass"} and t["pass"] for t in data["thresholds"])
    # the campaign's eight findings; one sample per cohesion decides none of them (known answer)
    assert [f["key"] for f in data["findings"]] == ["a", "a2", "b", "c", "d", "e", "e'", "f"]
    assert all(f["verdict"] == "undecided" and f["n"] == 1 for f in data["findings"])
    assert data["tally"] == {"reproduced": 0, "not reproduced": 0, "undecided": 8}
    rows = data["variants"][0]["rows"]
    assert [r["cohesion_over_d"] for r in rows] == list(PAPER_COHESIONS)
    for r in rows:
        for key, typ in (("N", int), ("steps", int), ("wall_time_s", float), ("mlups", float)):
            assert isinstance(r[key], typ)
        assert r["error"] is None  # no error column for a validation run (NaN, written as null)
        # the judged line fit (measured dP_s, non-overlapping windows) recovers the synthetic law
        assert r["k_d"] == pytest.approx(200.0, rel=0.15) and r["N"] >= 3
        assert r["class_a"] == "success" and r["fraction_T"] >= 0.9
    names = {f["file"] for f in data["figures"]}
    assert {"fig4_snapshots.png", "fig5_eroded_fraction.png", "rate_tau_windows.png", "bonelli_D.png"} <= names
    for n in names:
        assert (folder / n).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_good_report_text(good_report):
    _, folder = good_report
    md = (folder / "report.md").read_text()
    assert "**Verdict: PASS**" in md and "NOT REPRODUCED" not in md
    assert "Findings: 0 reproduced, 0 not reproduced, 8 undecided of 8" in md
    assert md.count("| UNDECIDED |") == 8
    assert "cannot decide a test over samples" in md
    assert "The criteria, fixed before the runs" in md and "The measurements they judge" in md
    assert "Wan & Fell" in md and "1e-06 to 0.1" in md and "fitted k_d (eq. 9, measured dP_s)" in md
    assert "DE steps/s" in md and "LB steps/s" in md
    assert "| packing fraction of the sample before drilling (pack.py) | 0.8 |" in md
    assert "| coordination number before drilling (contacts per disk) | 3.5 |" in md
    page = (folder / "report.html").read_text()
    assert page.count("data:image/png;base64,") == md.count("![Figure")
    assert "http://" not in page and "https://" not in page and "<link" not in page and "<script" not in page


def test_seeds_are_paired_and_decide(tmp_path):
    """Five samples (seeds) x three cohesions, each cohesion later than the one below in every seed:
    the report pairs the runs by seed, and the sign test of (b) decides (5 of 5: p = 0.031)."""
    runs = []
    for seed in range(5):
        runs += [make_fake_run(tmp_path / f"s{seed}" / f"C{c:g}", cohesion=c, tau_c=FAKE_TAU_C[c], seed=seed,
                               k_d=200.0 * (1 + 0.02 * seed), fields=False) for c in PAPER_COHESIONS]
    rc = het_report.main(["--runs", *map(str, runs), "--reports", str(tmp_path / "r"), "--mode", "reduced"])
    assert rc == 0
    data = json.loads((tmp_path / "r" / "validation" / "het" / "result.json").read_text())
    f = {x["key"]: x for x in data["findings"]}
    assert f["b"]["n"] == 5 and f["b"]["verdict"] == "reproduced"
    assert len(data["variants"][0]["rows"]) == 15


def test_failing_set_still_writes_the_report_and_says_why(failing_report):
    proc, folder = failing_report
    assert proc.returncode == 0, proc.stderr
    assert "verdict PASS" in proc.stdout  # nothing erodes: a finding, not a pipeline failure
    data = json.loads((folder / "result.json").read_text())
    assert data["verdict"] == "pass" and all(t["pass"] for t in data["thresholds"])
    assert data["mode"] == "reduced"
    f = {x["key"]: x for x in data["findings"]}
    assert f["a"]["verdict"] != "reproduced"
    md = (folder / "report.md").read_text()
    assert "Nothing was eroded" in md
    assert "bond strength" in md
    assert "erosion (final Me/M0 >= 0.01) starts between dP = 0.3 Pa" in md
    assert (folder / "extra_runs.png").is_file() and (folder / "fig4_snapshots.png").is_file()
    json.dumps(data, allow_nan=False)  # NaN were written as null


def test_real_errors_exit_non_zero(tmp_path, capsys):
    assert het_report.main(["--runs", str(tmp_path / "nowhere"), "--reports", str(tmp_path / "r")]) == 2
    p = make_fake_run(tmp_path / "run", fields=False, t_end=0.5)
    (p / "het_meta.json").unlink()
    assert het_report.main(["--runs", str(p), "--reports", str(tmp_path / "r")]) == 2
    assert "het_meta.json" in capsys.readouterr().err
    assert not (tmp_path / "r" / "validation" / "het" / "result.json").exists()


def test_diagnosis_of_a_run_that_barely_erodes(tmp_path):
    from analysis import rundata, verdicts
    from analysis.pipeline import analyse_run
    import analyse_run as ar
    p = make_fake_run(tmp_path / "slow", tau_c=0.0095, t_end=1.0, fields=False)  # R_c just below R0
    a = analyse_run(rundata.load_run(p))
    assert 0.0 < a.final_fraction < verdicts.SUCCESS_FRACTION
    text = " ".join(het_report.diagnosis([a], verdicts.judge([ar.analyse(p)])))
    assert "Only a small part of the sample eroded" in text and "grains" in text


def test_damping_study_is_compared_run_by_run(tmp_path):
    """Extra runs of the same cohesions and dP with another local damping: the report compares them
    per cohesion (eroded fraction, times to 0.25 and 0.5) and draws every run's Me/M0 against time."""
    runs = [make_fake_run(tmp_path / "main" / f"C{c:g}", cohesion=c, t_end=1.0, fields=False) for c in PAPER_COHESIONS]
    for p in runs:
        meta = json.loads((p / "het_meta.json").read_text())
        meta["local_damping"] = 0.2
        (p / "het_meta.json").write_text(json.dumps(meta))
    extra = [make_fake_run(tmp_path / "undamped" / f"C{c:g}", cohesion=c, k_d=400.0, t_end=1.0, fields=False)
             for c in PAPER_COHESIONS]  # no local_damping in the meta, none in the scene: 0
    rc = het_report.main(["--runs", *map(str, runs), "--extra-runs", *map(str, extra),
                          "--reports", str(tmp_path / "reports"), "--mode", "reduced"])
    assert rc == 0
    folder = tmp_path / "reports" / "validation" / "het"
    md = (folder / "report.md").read_text()
    assert "Damping study:" in md
    for c in PAPER_COHESIONS:
        assert f"C/d = {c:g} N/m, dP = 0.2 Pa: damping 0: final Me/M0 = " in md
    assert md.count("; damping 0.2: final Me/M0 = ") == 3
    assert (folder / "study_eroded_fraction.png").is_file()
    assert not (folder / "extra_runs.png").exists()  # no dP sweep among the extra runs
    data = json.loads((folder / "result.json").read_text())
    rows = data["variants"][-1]["rows"]
    assert sorted(r["local damping"] for r in rows) == [0.0] * 3 + [0.2] * 3
    assert all("_t" not in r for r in rows)


def test_a_diverged_study_run_is_a_point_of_its_study(tmp_path):
    """A dP-sweep run the solver stopped as diverged (no particles_final.csv, status "diverged") is
    read from its time series and named as diverged in the onset text."""
    runs = [make_fake_run(tmp_path / "main" / f"C{c:g}", cohesion=c, tau_c=0.02, t_end=1.0, fields=False)
            for c in PAPER_COHESIONS]  # nothing erodes at dP = 0.2 Pa
    hot = make_fake_run(tmp_path / "sweep" / "dP1", cohesion=0.25, tau_c=0.02, dP=1.0, t_end=1.0, fields=False)
    (hot / "particles_final.csv").unlink()
    s = json.loads((hot / "summary.json").read_text())
    s["status"] = "diverged"
    (hot / "summary.json").write_text(json.dumps(s))
    rc = het_report.main(["--runs", *map(str, runs), "--extra-runs", str(hot),
                          "--reports", str(tmp_path / "reports"), "--mode", "reduced"])
    assert rc == 0
    md = (tmp_path / "reports" / "validation" / "het" / "report.md").read_text()
    assert "starts between dP = 0.2 Pa" in md and "was stopped by the solver as diverged" in md
    # a run that fails otherwise is still an error
    (hot / "summary.json").write_text(json.dumps(dict(s, status="ok")))
    assert het_report.main(["--runs", *map(str, runs), "--extra-runs", str(hot),
                            "--reports", str(tmp_path / "r2"), "--mode", "reduced"]) == 2
