import json
from pathlib import Path

import pytest

from harness import baseline as bl
from harness import Case, index, report
from harness import thresholds as th

FAKE = Path(__file__).with_name("fake_lbde.py")
REF = {"description": "numbers vs numbers", "source": "nobody (2024)"}


def fake_result(err=1e-3, order=2.0, cd=1.5, roundoff=3e-14, wall=0.7, failing=False):
    rows = [{"N": 8, "error": 4 * err, "observed_order": None, "steps": 100, "wall_time_s": wall,
             "mlups": 10.0 / wall, "cd": cd, "converged": True},
            {"N": 16, "error": err, "observed_order": order, "steps": 400, "wall_time_s": wall,
             "mlups": 12.0 / wall, "cd": cd * 1.001, "converged": True}]
    thr = [th.within("LSQ observed order", order, 1.9, 2.1),
           th.at_most("max relative L2 error", 4 * err, 1e-1 if not failing else 1e-9),
           th.at_most("exact variant error", roundoff, 1e-10),
           th.equal_to("runs that did not converge", 0, 0)]
    return report.make_result("fake", "A fake case", REF, {}, [{"name": "bgk", "rows": rows}], thr,
                              [], "gate")


POLICY = bl.Policy(rel=1e-3)


def figs(**kw):
    return {f["name"]: f for f in bl.figures_from_result(fake_result(**kw), POLICY)}


def test_threshold_sense_from_limit_text():
    assert bl.threshold_sense("<= 0.005") == ("lower", None, 0.005)
    assert bl.threshold_sense(">= 1.9") == ("higher", None, 1.9)
    assert bl.threshold_sense("in [1.9, 2.1]") == pytest.approx(("centre", 2.0, 0.1))
    assert bl.threshold_sense("== 0") == ("centre", 0.0, 0.0)
    assert bl.threshold_sense("odd text") == ("both", None, 0.0)


def test_figures_take_thresholds_and_rows_but_no_timings():
    f = figs()
    assert f["threshold: LSQ observed order"]["sense"] == "centre"
    assert f["threshold: LSQ observed order"]["ref"] == pytest.approx(2.0)
    # abs floor of a threshold figure: 1 % of its limit's scale, 10 % for a round-off limit
    assert f["threshold: exact variant error"]["abs"] == pytest.approx(1e-11)
    assert f["threshold: runs that did not converge"]["abs"] == 0.0
    assert f["bgk, N = 16: error"]["sense"] == "small"
    assert f["bgk, N = 16: cd"]["sense"] == "both"
    assert f["bgk, N = 16: converged"]["value"] == 1.0
    assert "bgk, N = 8: observed_order" not in f          # None: not a figure
    assert not any("wall_time_s" in n or "mlups" in n for n in f)


def test_rules_override_and_skip():
    pol = bl.Policy(rel=1e-3, rules=[("*: cd", bl.Tol(rel=0.05)), ("*converged", bl.SKIP)])
    f = {x["name"]: x for x in bl.figures_from_result(fake_result(), pol)}
    assert f["bgk, N = 8: cd"]["rel"] == 0.05
    assert not any(n.endswith("converged") for n in f)


def test_no_baseline_is_not_a_failure(tmp_path):
    cmp = bl.compare(list(figs().values()), tmp_path / "none.json", "gate")
    assert cmp["status"] == "no baseline" and cmp["regressions"] == 0
    assert "no baseline" in bl.summary(cmp)


def test_same_run_against_its_own_baseline_is_all_same(tmp_path):
    path = tmp_path / "baseline.json"
    msgs = bl.update(list(figs().values()), path, "gate", "fake")
    assert msgs[-1].startswith("baseline gate written")
    cmp = bl.compare(list(figs().values()), path, "gate")
    assert cmp["status"] == "compared" and cmp["regressions"] == 0
    assert set(cmp["counts"]) == {"same"}
    # an update that changes nothing leaves the file alone and says so
    text = path.read_text()
    assert bl.update(list(figs().values()), path, "gate", "fake") == [f"baseline gate unchanged: {bl.display_path(path)}"]
    assert path.read_text() == text
    # one figure per line, valid JSON
    data = json.loads(text)
    assert len(data["modes"]["gate"]["figures"]) == len(figs())
    assert text.count("\n") >= len(figs())


def test_worse_beyond_tolerance_fails_with_one_line_per_figure(tmp_path):
    path = tmp_path / "baseline.json"
    bl.update(list(figs(err=1e-3).values()), path, "gate", "fake")
    cmp = bl.compare(list(figs(err=1.5e-3).values()), path, "gate")   # errors 50 % worse
    worse = {e["name"] for e in cmp["entries"] if e["status"] == "worse"}
    assert worse == {"threshold: max relative L2 error", "bgk, N = 8: error", "bgk, N = 16: error"}
    assert cmp["regressions"] == 3
    lines = bl.lines(cmp)
    line = next(x for x in lines if "bgk, N = 16: error" in x)
    assert line == "WORSE  bgk, N = 16: error: baseline 0.001, now 0.0015, tolerance 1e-06"
    assert "FAIL" in lines[-1]


def test_inside_tolerance_passes(tmp_path):
    path = tmp_path / "baseline.json"
    bl.update(list(figs(err=1e-3).values()), path, "gate", "fake")
    cmp = bl.compare(list(figs(err=1e-3 * (1 + 5e-4)).values()), path, "gate")
    assert cmp["regressions"] == 0 and set(cmp["counts"]) == {"same"}


def test_order_drifting_from_its_centre_fails_and_back_is_better(tmp_path):
    path = tmp_path / "baseline.json"
    bl.update(list(figs(order=2.000).values()), path, "gate", "fake")
    cmp = bl.compare(list(figs(order=1.93).values()), path, "gate")   # inside [1.9, 2.1]
    st = {e["name"]: e["status"] for e in cmp["entries"]}
    assert st["threshold: LSQ observed order"] == "worse"
    assert st["bgk, N = 16: observed_order"] == "changed"
    bl.update(list(figs(order=1.93).values()), path, "gate", "fake")
    cmp = bl.compare(list(figs(order=2.0).values()), path, "gate")
    st = {e["name"]: e["status"] for e in cmp["entries"]}
    assert st["threshold: LSQ observed order"] == "better"


def test_better_passes_and_says_tighten(tmp_path):
    path = tmp_path / "baseline.json"
    bl.update(list(figs(err=1e-3).values()), path, "gate", "fake")
    cmp = bl.compare(list(figs(err=0.5e-3).values()), path, "gate")
    assert cmp["regressions"] == 0 and cmp["counts"]["better"] == 3
    assert any("can be tightened" in x for x in bl.lines(cmp))


def test_roundoff_figure_judged_on_its_floor(tmp_path):
    path = tmp_path / "baseline.json"
    bl.update(list(figs(roundoff=3e-14).values()), path, "gate", "fake")
    same = bl.compare(list(figs(roundoff=9e-14).values()), path, "gate")   # round-off noise
    assert same["regressions"] == 0
    worse = bl.compare(list(figs(roundoff=5e-11).values()), path, "gate")  # still < 1e-10 limit
    assert [e["name"] for e in worse["entries"] if e["status"] == "worse"] == \
        ["threshold: exact variant error"]


def test_changed_and_missing_fail_new_passes(tmp_path):
    path = tmp_path / "baseline.json"
    bl.update(list(figs().values()), path, "gate", "fake")
    now = list(figs(cd=1.6).values())
    now = [f for f in now if f["name"] != "bgk, N = 8: converged"]
    now.append(bl.figure("a new figure", 1.0))
    cmp = bl.compare(now, path, "gate")
    st = {e["name"]: e["status"] for e in cmp["entries"]}
    assert st["bgk, N = 8: cd"] == "changed" and st["bgk, N = 8: converged"] == "missing"
    assert st["a new figure"] == "new"
    assert cmp["regressions"] == 3
    assert cmp["entries"][0]["status"] in bl.FAILING      # failures listed first


def test_nan_now_is_worse(tmp_path):
    path = tmp_path / "baseline.json"
    bl.update([bl.figure("x", 1.0, "lower")], path, "gate", "fake")
    assert bl.compare([bl.figure("x", float("nan"), "lower")], path, "gate")["regressions"] == 1


def test_trend_never_gates(tmp_path):
    path = tmp_path / "baseline.json"
    bl.update([bl.figure("speed-up", 1.9, "higher", rel=0.1)], path, "gate", "bench")
    cmp = bl.compare([bl.figure("speed-up", 1.0, "higher", rel=0.1)], path, "gate", gating=False)
    assert cmp["entries"][0]["status"] == "worse" and cmp["regressions"] == 0
    assert "never gating" in bl.summary(cmp)


def test_update_reports_what_changed(tmp_path):
    path = tmp_path / "baseline.json"
    bl.update([bl.figure("a", 1.0), bl.figure("b", 2.0)], path, "gate", "c")
    msgs = bl.update([bl.figure("a", 1.5), bl.figure("c", 3.0)], path, "gate", "c")
    assert "changed  a: 1 -> 1.5" in msgs and "added    c: 3" in msgs and "removed  b: 2" in msgs
    # modes are independent sections
    bl.update([bl.figure("a", 7.0)], path, "full", "c")
    data = bl.load(path)
    assert data["modes"]["gate"]["figures"]["a"]["value"] == 1.5
    assert data["modes"]["full"]["figures"]["a"]["value"] == 7.0


# ---- the gate through Case.main: what a case's exit status does ----------------------------

def run_case(tmp_path, capsys, result_kw, extra=()):
    def body(case):
        r = fake_result(**result_kw)
        case.parameters, case.variants, case.thresholds = r["parameters"], r["variants"], r["thresholds"]
    pol = bl.Policy(path=tmp_path / "case" / "baseline.json", rel=1e-3)
    rc = Case("fake", "A fake case", REF, baseline=pol).main(body, argv=["--lbde", str(FAKE), "--reports", str(tmp_path / "reports"),
                           "--mode", "gate", *extra])
    out = capsys.readouterr().out
    data = json.loads((tmp_path / "reports" / "verification" / "fake" / "result.json").read_text())
    return rc, out, data


def test_case_without_baseline_passes_and_says_so(tmp_path, capsys):
    rc, out, data = run_case(tmp_path, capsys, {})
    assert rc == 0 and "no baseline" in out
    assert data["baseline"]["status"] == "no baseline"
    md = (tmp_path / "reports" / "verification" / "fake" / "report.md").read_text()
    assert "No baseline" in md and "no baseline for mode gate" in md


def test_stricter_baseline_makes_the_case_fail(tmp_path, capsys):
    rc, out, _ = run_case(tmp_path, capsys, {}, ["--update-baseline"])
    assert rc == 0 and "baseline gate written" in out
    rc, out, data = run_case(tmp_path, capsys, {})
    assert rc == 0 and data["verdict"] == "pass" and "baseline pass" in out
    # make the committed baseline stricter than the "solver": half its error
    path = tmp_path / "case" / "baseline.json"
    b = json.loads(path.read_text())
    b["modes"]["gate"]["figures"]["bgk, N = 16: error"]["value"] = 0.5e-3
    path.write_text(json.dumps(b))
    rc, out, data = run_case(tmp_path, capsys, {})
    assert rc == 1 and data["verdict"] == "fail"
    assert "[fake] WORSE  bgk, N = 16: error: baseline 0.0005, now 0.001, tolerance 5e-07" in out
    assert all(t["pass"] for t in data["thresholds"])   # the thresholds alone would pass
    md = (tmp_path / "reports" / "verification" / "fake" / "report.md").read_text()
    assert "| bgk, N = 16: error | 0.0005 | 0.001 | +100 % |" in md and "WORSE" in md
    # the index lists the regression before the table of cases
    index.write_index(tmp_path / "reports")
    imd = (tmp_path / "reports" / "index.md").read_text()
    assert imd.index("bgk, N = 16: error") < imd.index("## Cases")
    assert "## Regressions against the baselines (1)" in imd


def test_failing_case_does_not_update_its_baseline(tmp_path, capsys):
    rc, out, _ = run_case(tmp_path, capsys, {"failing": True}, ["--update-baseline"])
    assert rc == 1 and "baseline NOT updated" in out
    assert not (tmp_path / "case" / "baseline.json").exists()


def test_index_lists_improvements_first(tmp_path, capsys):
    run_case(tmp_path, capsys, {}, ["--update-baseline"])
    rc, out, _ = run_case(tmp_path, capsys, {"err": 0.5e-3})
    assert rc == 0 and "can be tightened" in out
    index.write_index(tmp_path / "reports")
    imd = (tmp_path / "reports" / "index.md").read_text()
    assert "## Improvements beyond tolerance: the baselines can be tightened (3)" in imd
    assert imd.index("better: bgk, N = 16: error") < imd.index("## Cases")
    page = (tmp_path / "reports" / "index.html").read_text()
    assert "Regressions against the baselines (0)" in page


def test_gate_for_other_kinds_of_case(tmp_path):
    """The plug-in a validation case (HET: figures per seed) or the benchmark uses."""
    path = tmp_path / "het" / "baseline.json"
    figs = [bl.figure("seed 1: eroded mass at 40 s [kg/m]", 0.012, "both", rel=1e-3),
            bl.figure("seed 1: erosion coefficient", 3.1e-4, "both", rel=1e-3)]
    cmp, out = bl.gate(figs, path, "reduced", "het")
    assert cmp["status"] == "no baseline" and cmp["regressions"] == 0
    cmp, out = bl.gate(figs, path, "reduced", "het", write=True)
    assert any("written" in x for x in out) and cmp["regressions"] == 0
    figs[0]["value"] = 0.013
    cmp, out = bl.gate(figs, path, "reduced", "het")
    assert cmp["regressions"] == 1
    assert "CHANGED  seed 1: eroded mass at 40 s [kg/m]: baseline 0.012, now 0.013, tolerance 1.2e-05" in out


def test_rows_named_by_their_id_keys_and_nan_is_no_figure():
    rows = [{"N": 32, "lambda": 0.8, "Ma": 0.1, "error": 1e-3},
            {"N": 32, "lambda": 0.8, "Ma": 0.4, "error": float("nan")},
            {"N": 32, "lambda": 1.0, "Ma": 0.1, "error": 2e-3}]
    res = report.make_result("m", "t", REF, {}, [{"name": "map", "rows": rows}], [], [], "gate")
    names = [f["name"] for f in bl.figures_from_result(res, bl.Policy(row_id=("lambda", "Ma")))]
    assert names == ["map, N = 32, lambda = 0.8, Ma = 0.1: error", "map, N = 32, lambda = 1, Ma = 0.1: error"]
    # without ids, rows of equal N are numbered in order
    names = [f["name"] for f in bl.figures_from_result(res, bl.Policy())]
    assert "map, N = 32: error #2" in names and "map, N = 32: lambda #3" in names


def test_extended_compares_with_full_until_it_has_its_own(tmp_path, capsys):
    rc, out, _ = run_case(tmp_path, capsys, {}, ["--mode", "full", "--update-baseline"])
    assert rc == 0 and "baseline full written" in out
    # --extended with the same figures: compared with full, nothing written twice
    rc, out, data = run_case(tmp_path, capsys, {}, ["--mode", "full", "--extended", "--update-baseline"])
    assert rc == 0 and "not written twice" in out and data["baseline"]["mode"] == "full"
    assert set(bl.load(tmp_path / "case" / "baseline.json")["modes"]) == {"full"}
    rc, out, data = run_case(tmp_path, capsys, {"err": 2e-3}, ["--mode", "full", "--extended"])
    assert rc == 1 and "WORSE" in out


VERIFICATION = Path(__file__).resolve().parents[2]


def committed(case, mode, name):
    """One figure of a committed baseline, as a figure dict (value, sense, tolerance)."""
    e = bl.load(VERIFICATION / case / "baseline.json")["modes"][mode]["figures"][name]
    return bl.figure(name, e["value"], e["sense"], e["rel"], e["abs"], e.get("ref"))


@pytest.mark.parametrize("case, mode, name, now", [
    # the issue's examples: inside their thresholds (0.5 %; 1.9..2.1), caught by the baselines
    ("disk_drag", "full", "threshold: Bouzidi interpolated bounce-back: C_D relative error at D/h = 40",
     0.0049),
    ("disk_drag", "full", "Bouzidi interpolated bounce-back, N = 40: error", 0.0049),
    ("poiseuille", "gate", "threshold: BGK, lambda = 1.1: LSQ observed order, N = 8..32", 1.93),
])
def test_committed_baselines_catch_the_issue_examples(case, mode, name, now):
    f = committed(case, mode, name)
    assert bl.judge(f, f["value"]) == "same"
    g = dict(f, value=now)
    assert bl.judge(g, f["value"]) == "worse"



def test_benchmark_trend_is_same_run_ratios_and_never_gates(tmp_path):
    import importlib.util
    spec = importlib.util.spec_from_file_location("perf_case", VERIFICATION / "performance" / "case.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    pol = mod.BASELINE
    assert pol.gating is False
    rows = [{"N": 1, "kernel": "bgk", "store": "in_place", "mlups": 300.0, "MLUPS / roofline": 0.8},
            {"N": 2, "item": "drag scene", "speed-up": 1.7, "1 thread": 10.0}]
    res = report.make_result("benchmark", "t", REF, {}, [{"name": "v", "rows": rows}], [], [], "full",
                             kind="performance")
    figs = bl.figures_from_result(res, pol)
    assert [(f["name"], f["sense"]) for f in figs] == [("bgk, in_place, N = 1: MLUPS / roofline", "higher"),
                                                       ("drag scene, N = 2: speed-up", "higher")]
    path = tmp_path / "baseline.json"
    bl.update(figs, path, "full", "benchmark")
    figs[1]["value"] = 1.0                                   # 40 % slower scaling: a trend, not a failure
    cmp = bl.compare(figs, path, "full", gating=pol.gating)
    assert cmp["counts"]["worse"] == 1 and cmp["regressions"] == 0


def test_baseline_tool_knows_every_case_and_refuses_what_it_cannot_do(tmp_path):
    """`baseline.py update|check` (from written reports, no solver run) knows every verification case
    by its name, with its policy; an unknown case or a case without a report is an error, not a
    silent no-op."""
    root = Path(bl.__file__).resolve().parents[1]
    cases = bl.case_modules(root)
    assert {"disk_torque", "zouhe_channel", "poiseuille"} <= set(cases)
    assert all(isinstance(name, str) for name in cases)
    assert cases["disk_torque"][1] is not None and cases["disk_torque"][1].path.name == "baseline.json"
    assert bl.main(["--reports", str(tmp_path), "check", "no_such_case"]) == 2
    assert bl.main(["--reports", str(tmp_path), "check", "poiseuille"]) == 2  # no report written
    assert bl.main(["check", "--reports", str(tmp_path), "poiseuille"]) == 2  # the README's order of arguments
