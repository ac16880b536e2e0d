import datetime
import json

from harness import figures, report


def fake_result(tmp_mode="gate"):
    class Run:  # the part of runner.SolverRun that make_rows reads
        def __init__(self, steps):
            self.summary = {"steps": steps, "wall_time_s": 0.5, "mlups": 12.0}

    rows = report.make_rows([8, 16, 32], [4e-2, 1e-2, 2.5e-3], [Run(100), Run(400), Run(1600)],
                            [{"wall_offset_h": 0.1}, {"wall_offset_h": 0.05}, {"wall_offset_h": 0.025}])
    thr = [{"name": "order", "value": 2.0, "limit": "in [1.9, 2.1]", "pass": True},
           {"name": "error", "value": 2e-10, "limit": "<= 1e-10", "pass": False}]
    return report.make_result(
        "fakecase", "A fake case", {"description": "numbers vs numbers", "source": "nobody (2024)"},
        {"H": "1e-3 m", "lambda": 1.1}, [{"name": "bgk", "rows": rows}], thr,
        [{"file": "profile.png", "caption": "a profile"}], tmp_mode)


def test_result_schema_and_files(tmp_path):
    res = fake_result()
    fig = figures.convergence_figure([{"label": "bgk", "N": [8, 16, 32],
                                       "error": [4e-2, 1e-2, 2.5e-3], "order": 2.0}])
    folder = report.write_report(res, {"profile.png": figures.png_bytes(fig)}, tmp_path,
                                 notes=["A note with `code`."])
    assert folder == tmp_path / "verification" / "fakecase"
    data = json.loads((folder / "result.json").read_text())
    assert set(data) == {"case", "title", "kind", "reference", "parameters", "variants",
                         "thresholds", "verdict", "figures", "mode", "generated"}
    assert data["kind"] == "verification" and data["mode"] == "gate"
    assert data["verdict"] == "fail"  # one threshold fails
    assert set(data["reference"]) == {"description", "source"}
    row = data["variants"][0]["rows"][1]
    for key, typ in (("N", int), ("error", float), ("steps", int), ("wall_time_s", float),
                     ("mlups", float)):
        assert isinstance(row[key], typ)
    assert data["variants"][0]["rows"][0]["observed_order"] is None
    assert abs(row["observed_order"] - 2.0) < 1e-12
    assert row["wall_offset_h"] == 0.05
    for t in data["thresholds"]:
        assert set(t) == {"name", "value", "limit", "pass"}
    datetime.datetime.fromisoformat(data["generated"])
    md = (folder / "report.md").read_text()
    assert "| N | error | observed order | steps | wall time (s) | MLUPS | wall_offset_h |" in md
    assert "FAIL" in md and "profile.png" in md
    page = (folder / "report.html").read_text()
    assert "data:image/png;base64," in page and "<code>code</code>" in page
    assert "http://" not in page and "https://" not in page and "<link" not in page
    assert (folder / "profile.png").read_bytes()[:4] == b"\x89PNG"


def test_all_pass_gives_pass_and_nan_is_json_null(tmp_path):
    res = fake_result()
    res["thresholds"] = [{"name": "x", "value": float("nan"), "limit": "<= 1", "pass": True}]
    res = report.make_result(res["case"], res["title"], res["reference"], res["parameters"],
                             res["variants"], res["thresholds"], [], "full")
    assert res["verdict"] == "pass"
    folder = report.write_report(res, {}, tmp_path)
    data = json.loads((folder / "result.json").read_text())
    assert data["thresholds"][0]["value"] is None


def test_no_thresholds_is_fail():
    res = fake_result()
    assert report.make_result("c", "t", res["reference"], {}, [], [], [], "gate")["verdict"] == "fail"


def test_half_integer_resolutions_keep_their_value():
    # R/h = 8 and 8.5 are two resolutions: the table and the baseline figure names must tell them apart
    rows = report.make_rows([8, 8.5, 9.0], [1e-2, 2e-2, 3e-2], [None, None, None], with_orders=False)
    assert [r["N"] for r in rows] == [8, 8.5, 9]
    assert isinstance(rows[0]["N"], int) and isinstance(rows[2]["N"], int)
    from harness import baseline as bl
    res = {"thresholds": [], "variants": [{"name": "simple", "rows": rows}]}
    names = [f["name"] for f in bl.figures_from_result(res, bl.Policy(path=None))]
    assert "simple, N = 8.5: error" in names and not any("#2" in n for n in names), names


def test_tables_show_only_their_own_columns():
    # a table of timings has no error or order column; a row without a solver run has no steps,
    # wall time or MLUPS column; "headers" renames or hides a column
    timing = {"name": "kernels", "rows": [{"N": 1, "steps": 10, "wall_time_s": 0.5, "mlups": 300.0,
                                           "kernel": "bgk"}], "headers": {"N": "threads", "steps": "iterations"}}
    no_run = {"name": "exact", "rows": report.make_rows([8, 16], [1e-14, 2e-14], [None, None], with_orders=False)}
    checks = {"name": "determinism", "rows": [{"N": 300, "steps": 300, "identical": True}], "headers": {"N": None}}
    assert report.variant_columns(timing) == (("N", "steps", "wall_time_s", "mlups", "kernel"),
                                             ["threads", "iterations", "wall time (s)", "MLUPS", "kernel"])
    assert report.variant_columns(no_run) == (("N", "error"), ["N", "error"])
    assert report.variant_columns(checks) == (("steps", "identical"), ["steps", "identical"])
    res = report.make_result("c", "t", {"description": "d", "source": "s"}, {}, [timing, no_run, checks],
                             [{"name": "x", "value": 0.0, "limit": "<= 1", "pass": True}], [], "gate")
    md = report.render_markdown(res)
    assert "| threads | iterations | wall time (s) | MLUPS | kernel |" in md
    assert "| N | error |" in md and "| N | error | observed order" not in md
    assert "| steps | identical |" in md
    assert "–" not in md.split("## Thresholds")[0], md
