"""Per-case report: result.json (the shared schema), report.md and a self-contained report.html.

Schema of result.json (shared by verification, validation and performance cases):
    {"case", "title", "kind", "reference": {"description", "source"}, "parameters": {...},
     "variants": [{"name", "rows": [{"N", "error", "observed_order", "steps", "wall_time_s",
                                      "mlups", ...extra}], ["headers": {key: header or None}]}],
     "thresholds": [{"name", "value", "limit", "pass"}], "verdict": "pass"|"fail",
     "figures": [{"file", "caption"}], "mode": "gate"|"full", "generated": ISO time,
     "baseline": {"status": "compared"|"no baseline", "path", "mode", "gating", "regressions",
                  "counts": {status: n}, "entries": [{"name", "baseline", "now", "tolerance",
                  "sense", "status"}]}}   (added by cli.execute: harness/baseline.py)
A variant's table shows only the columns that apply to it (variant_columns): a column of the
fixed keys that no row fills is left out, and "headers" renames or hides a column.
Files go to REPORTS/<kind>/<case>/ (e.g. reports/verification/poiseuille/).
"""
from __future__ import annotations

import base64
import datetime as _dt
import html
import json
import math
import re
from pathlib import Path

from . import analysis

ROW_KEYS = ("N", "error", "observed_order", "steps", "wall_time_s", "mlups")
ROW_HEAD = {"N": "N", "error": "error", "observed_order": "observed order", "steps": "steps",
            "wall_time_s": "wall time (s)", "mlups": "MLUPS"}


def make_row(n: float, error: float, observed_order, run=None, **extra) -> dict:
    """One table row; steps, wall time and MLUPS come from the solver run's summary."""
    s = run.summary if run is not None else {}
    row = {"N": int(n) if float(n).is_integer() else float(n), "error": float(error),  # R/h = 8.5 stays 8.5
           "observed_order": None if observed_order is None else float(observed_order),
           "steps": int(s.get("steps", 0)), "wall_time_s": float(s.get("wall_time_s", 0.0)),
           "mlups": float(s.get("mlups", 0.0))}
    row.update(extra)
    return row


def make_rows(ns, errors, runs, extras=None, with_orders: bool = True) -> list:
    """Rows for one variant, with the pair-wise observed order between consecutive N
    (with_orders=False: None, for errors at round-off level where an order means nothing)."""
    orders = analysis.pair_orders(ns, errors) if with_orders else [None] * len(ns)
    extras = extras or [{} for _ in ns]
    return [make_row(n, e, o, r, **x) for n, e, o, r, x in zip(ns, errors, orders, runs, extras)]


def make_result(case: str, title: str, reference: dict, parameters: dict, variants: list,
                thresholds: list, figures: list, mode: str, kind: str = "verification") -> dict:
    verdict = "pass" if thresholds and all(t["pass"] for t in thresholds) else "fail"
    return {"case": case, "title": title, "kind": kind, "reference": reference,
            "parameters": parameters, "variants": variants, "thresholds": thresholds,
            "verdict": verdict, "figures": figures, "mode": mode,
            "generated": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")}


def fmt(v, key: str = "") -> str:
    """Table text for a value; errors always in scientific notation."""
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if key == "observed_order":
            return f"{v:.3f}"
        if key == "error" or "err" in key or v == 0.0 or abs(v) < 1e-3 or abs(v) >= 1e6:
            return f"{v:.3e}"
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    return str(v)


def _tables(result: dict) -> list:
    """(heading, header, rows) for parameters, each variant and the thresholds."""
    out = [("Parameters", ["name", "value"],
            [[k, fmt(v)] for k, v in result["parameters"].items()])]
    for var in result["variants"]:
        keys, head = variant_columns(var)
        rows = [[fmt(r.get(k), k) for k in keys] for r in var["rows"]]
        out.append((f"Variant: {var['name']}", head, rows))
    base = {e["name"]: e for e in result.get("baseline", {}).get("entries", [])}

    def base_cells(name):
        e = base.get(name)
        if e is None:
            return ["–", "–"]
        return [_g(e["baseline"]), e["status"]]

    out.append(("Thresholds", ["name", "measured", "limit", "verdict", "baseline", "vs baseline"],
                [[t["name"], f"{float(t['value']):.6g}", t["limit"],
                  "PASS" if t["pass"] else "FAIL", *base_cells(f"threshold: {t['name']}")]
                 for t in result["thresholds"]]))
    b = result.get("baseline")
    if b and b.get("entries"):
        out.append((baseline_heading(b),
                    ["figure", "baseline", "now", "change", "tolerance", "sense", "status"],
                    [[e["name"], _g(e["baseline"]), _g(e["now"]), _change(e), _g(e["tolerance"]),
                      e["sense"], _status_cell(e["status"], b.get("gating", True))]
                     for e in b["entries"]]))
    return out


# Columns that make_row fills with 0 when a row has no solver run: shown only if a row has a run.
RUN_KEYS = ("steps", "wall_time_s", "mlups")


def variant_columns(var: dict) -> tuple:
    """(row keys, headers) of a variant's table: only the columns that apply to it. A column of
    ROW_KEYS is shown when some row has a value for it (not None; for the run's steps, wall time and
    MLUPS not 0 either, which make_row writes for a row without a solver run); every other key of
    a row is shown. var["headers"] (optional) renames a column ({"N": "threads"}) or hides it
    ({"N": None}: e.g. an N that repeats another column or is the same on every row)."""
    rows, names = var["rows"], var.get("headers", {})

    def applies(k):
        vals = [r.get(k) for r in rows]
        if k in RUN_KEYS:
            return any(v is not None and v != 0 for v in vals)
        return any(v is not None for v in vals)

    keys = [k for k in ROW_KEYS if applies(k)]
    keys += list(dict.fromkeys(k for r in rows for k in r if k not in ROW_KEYS))
    keys = [k for k in keys if names.get(k, k) is not None]
    return tuple(keys), [names.get(k) or ROW_HEAD.get(k, k) for k in keys]


def _g(v) -> str:
    """Baseline and now with the same 6 significant digits, so that they read side by side."""
    return "–" if v is None else f"{v:.6g}"


def _change(e: dict) -> str:
    b, n = e["baseline"], e["now"]
    if b is None or n is None:
        return "–"
    if b == n:
        return "0"
    if b != 0:
        return f"{(n - b) / abs(b) * 100:+.3g} %"
    return f"{n - b:+.3e}"


def _status_cell(status: str, gating: bool) -> str:
    if not gating:
        return f"trend: {status}"
    return {"worse": "WORSE", "changed": "CHANGED", "missing": "MISSING",
            "better": "better (tighten the baseline)"}.get(status, status)


def baseline_heading(b: dict) -> str:
    what = "Trend against the baseline (never gating)" if not b.get("gating", True) else \
        "Regression baseline"
    if b.get("status") != "compared":
        return f"{what}: no baseline for mode {b.get('mode')} ({b.get('path')})"
    c = b.get("counts", {})
    parts = ", ".join(f"{c[s]} {s}" for s in ("worse", "changed", "missing", "better", "new", "same")
                      if c.get(s))
    return f"{what}: {parts}"


def baseline_notes(result: dict) -> list:
    """A paragraph on the baseline gate for the report (none when the case has no policy)."""
    b = result.get("baseline")
    if not b or b.get("status") == "no policy":
        return []
    if b.get("status") != "compared":
        return [f"No baseline: this case has no committed baseline for mode `{b.get('mode')}` "
                f"(`{b.get('path')}`); its figures are listed but not compared. Write one with "
                "`case.py --update-baseline` (or `ci/report --update-baselines`) and commit it."]
    gate = ("Every figure is compared with its committed baseline (`" + str(b.get("path")) +
            "`): worse beyond its tolerance fails the case (also a value that changed, for "
            "figures without a better side, and a figure no longer produced); better beyond it "
            "passes and means the baseline can be tightened.") if b.get("gating", True) else (
            "Every figure is compared with its committed baseline (`" + str(b.get("path")) +
            "`) as a trend: timings are noisy on a shared machine, so this never fails the case.")
    tol = " Tolerance = max(rel |baseline|, abs)."
    return [gate + tol + (" " + b["why"] if b.get("why") else "")]


def _md_cell(s: str) -> str:
    return s.replace("|", "\\|")


# A report body is a list of blocks: ("h2", heading), ("p", text), ("table", header, rows) and
# ("fig", png file, caption); figures are numbered in their order. render_markdown/render_html put
# the title and verdict on top of the blocks (those of result_blocks unless a case gives its own).

def result_blocks(result: dict, notes: list = ()) -> list:
    """The body of a case's report: what is compared, the notes, the tables of result.json, figures."""
    ref = result["reference"]
    blocks = [("h2", "What is compared"), ("p", ref["description"]), ("p", f"Reference: {ref['source']}")]
    blocks += [("p", p) for p in list(notes) + baseline_notes(result)]
    for heading, head, rows in _tables(result):
        blocks += [("h2", heading), ("table", head, rows)]
    blocks.append(("h2", "Figures"))
    blocks += [("fig", f["file"], f["caption"]) for f in result["figures"]]
    return blocks


def _shows_baseline(result: dict) -> bool:
    return bool(result.get("baseline")) and result["baseline"].get("status") != "no policy"


def render_markdown(result: dict, notes: list = (), blocks: list | None = None) -> str:
    lines = [f"# {result['title']}", "",
             f"**Verdict: {result['verdict'].upper()}** — case `{result['case']}`, "
             f"kind {result['kind']}, mode `{result['mode']}`, generated {result['generated']}", "",
             *([f"**{baseline_heading(result['baseline'])}**", ""] if _shows_baseline(result) else [])]
    nfig = 0
    for b in result_blocks(result, notes) if blocks is None else blocks:
        if b[0] == "h2":
            lines += [f"## {b[1]}", ""]
        elif b[0] == "p":
            lines += [b[1], ""]
        elif b[0] == "table":
            lines += ["| " + " | ".join(_md_cell(str(h)) for h in b[1]) + " |", "|" + "---|" * len(b[1])]
            lines += ["| " + " | ".join(_md_cell(str(c)) for c in r) + " |" for r in b[2]]
            lines.append("")
        elif b[0] == "fig":
            nfig += 1
            lines += [f"![Figure {nfig}]({b[1]})", "", f"*Figure {nfig}: {b[2]}*", ""]
        else:
            raise ValueError(f"unknown report block {b[0]!r}")
    return "\n".join(lines)


CSS = """body{font-family:system-ui,sans-serif;max-width:62em;margin:2em auto;padding:0 1em;
color:#222;line-height:1.45}table{border-collapse:collapse;margin:.5em 0 1.5em}
td,th{border:1px solid #bbb;padding:.25em .6em;text-align:left;font-size:.92em}
th{background:#eee}code{background:#f3f3f3;padding:0 .2em}.pass{color:#1a7f37;font-weight:bold}
.fail{color:#c62828;font-weight:bold}figure{margin:1em 0 2em}img{max-width:100%}
figcaption{font-size:.9em;color:#444}"""


def _inline_html(text: str) -> str:
    """Escape text; `code` spans become <code>."""
    return re.sub(r"`([^`]+)`", r"<code>\1</code>", html.escape(text))


def _cell_html(c: str) -> str:
    if c in ("PASS", "FAIL"):
        return f'<td class="{c.lower()}">{c}</td>'
    if c in ("WORSE", "CHANGED", "MISSING", "worse", "changed", "missing", "NOT REPRODUCED"):
        return f'<td class="fail">{c}</td>'
    if c.startswith("better") or c == "REPRODUCED":
        return f'<td class="pass">{c}</td>'
    return f"<td>{_inline_html(c)}</td>"


def render_html(result: dict, notes: list = (), pngs: dict | None = None, blocks: list | None = None) -> str:
    v = result["verdict"]
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'>"
             f"<title>{html.escape(result['title'])}</title><style>{CSS}</style></head><body>",
             f"<h1>{html.escape(result['title'])}</h1>",
             f"<p><span class='{v}'>Verdict: {v.upper()}</span> — case "
             f"<code>{html.escape(result['case'])}</code>, kind {html.escape(result['kind'])}, "
             f"mode <code>{html.escape(result['mode'])}</code>, generated "
             f"{html.escape(result['generated'])}</p>",
             *([f"<p><b>{html.escape(baseline_heading(result['baseline']))}</b></p>"]
               if _shows_baseline(result) else [])]
    nfig, prev = 0, None
    for b in result_blocks(result, notes) if blocks is None else blocks:
        if b[0] == "h2":
            parts.append(f"<h2>{html.escape(b[1])}</h2>")
        elif b[0] == "p":
            parts.append(f"<p>{_inline_html(b[1])}</p>")
        elif b[0] == "table":
            head = "<table><tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in b[1]) + "</tr>"
            if prev == "h2":  # a table under its heading starts on the heading's line
                parts[-1] += head
            else:
                parts.append(head)
            parts += ["<tr>" + "".join(_cell_html(str(c)) for c in r) + "</tr>" for r in b[2]]
            parts.append("</table>")
        elif b[0] == "fig":
            nfig += 1
            data = base64.b64encode((pngs or {})[b[1]]).decode("ascii")
            parts.append(f"<figure><img alt='Figure {nfig}' src='data:image/png;base64,{data}'>"
                         f"<figcaption>Figure {nfig}: {_inline_html(b[2])}</figcaption>"
                         "</figure>")
        else:
            raise ValueError(f"unknown report block {b[0]!r}")
        prev = b[0]
    parts.append("</body></html>")
    return "\n".join(parts)


def _json_safe(obj):
    """NaN/inf are not JSON: write them as null; numpy scalars as Python numbers."""
    if type(obj).__module__ == "numpy" and hasattr(obj, "item"):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    return obj


def write_report(result: dict, pngs: dict, reports_root, notes: list = (), blocks: list | None = None,
                 prune: bool = False) -> Path:
    """Write result.json, report.md, report.html and the PNGs; return the case's report folder.
    blocks: the report's body, if not that of result_blocks; prune: delete the folder's PNGs that
    are not the report's."""
    missing = [f["file"] for f in result["figures"] if f["file"] not in pngs]
    missing += [b[1] for b in blocks or () if b[0] == "fig" and b[1] not in pngs]
    if missing:
        raise ValueError(f"figures without PNG data: {missing}")
    folder = Path(reports_root) / result["kind"] / result["case"]
    folder.mkdir(parents=True, exist_ok=True)
    if prune:
        for old in folder.glob("*.png"):
            if old.name not in pngs:
                old.unlink()
    (folder / "result.json").write_text(json.dumps(_json_safe(result), indent=2) + "\n")
    for name, data in pngs.items():
        (folder / name).write_bytes(data)
    (folder / "report.md").write_text(render_markdown(result, list(notes), blocks))
    (folder / "report.html").write_text(render_html(result, list(notes), pngs, blocks))
    return folder
