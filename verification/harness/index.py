"""Index of every report: scans REPORTS/**/result.json, writes REPORTS/index.md and index.html.

The index lists first the figures worse than their committed baseline beyond tolerance
(regressions: they fail their case), then those better beyond it (the baseline can be tightened),
then one row per case with its baseline comparison ("no baseline" when there is none).

    /usr/bin/python3 verification/harness/index.py --reports reports
"""
from __future__ import annotations

import argparse
import html
import json
import sys
from pathlib import Path

KIND_ORDER = ("verification", "validation", "performance")


def collect(reports_root: Path) -> list:
    """One entry per result.json: its fields plus the report's path relative to the root."""
    entries = []
    for path in sorted(Path(reports_root).glob("**/result.json")):
        try:
            r = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as exc:
            entries.append({"case": str(path.parent.name), "title": f"unreadable result.json: {exc}",
                            "kind": "unknown", "verdict": "fail", "mode": "-", "generated": "-",
                            "folder": path.parent.relative_to(reports_root).as_posix(),
                            "n_pass": 0, "n_thr": 0, "baseline": "unreadable",
                            "regressions": [], "improvements": []})
            continue
        thr = r.get("thresholds", [])
        b = r.get("baseline") or {}
        gating = b.get("gating", True)
        ents = b.get("entries", [])
        regress = [e for e in ents if e.get("status") in ("worse", "changed", "missing")]
        better = [e for e in ents if e.get("status") == "better"]
        entries.append({"case": r.get("case", path.parent.name), "title": r.get("title", ""),
                        "kind": r.get("kind", "unknown"), "verdict": r.get("verdict", "fail"),
                        "mode": r.get("mode", "-"), "generated": r.get("generated", "-"),
                        "folder": path.parent.relative_to(reports_root).as_posix(),
                        "n_pass": sum(1 for t in thr if t.get("pass")), "n_thr": len(thr),
                        "baseline": baseline_text(b),
                        "regressions": regress if gating else [],
                        "improvements": better if gating else []})
    rank = {k: i for i, k in enumerate(KIND_ORDER)}
    entries.sort(key=lambda e: (rank.get(e["kind"], len(rank)), e["kind"], e["case"]))
    return entries


def baseline_text(b: dict) -> str:
    """The index's baseline cell: counts of the comparison, or why there is none."""
    if not b:
        return "–"
    if b.get("status") == "no policy":
        return "no policy"
    if b.get("status") != "compared":
        return "no baseline"
    c = b.get("counts", {})
    text = ", ".join(f"{c[s]} {s}" for s in ("worse", "changed", "missing", "better", "new", "same")
                     if c.get(s)) or "no figures"
    return ("trend: " + text) if not b.get("gating", True) else text


def _g(v) -> str:
    return "–" if v is None else f"{v:.6g}"


def figure_lines(entries: list, key: str) -> list:
    """(case, folder, text) for every regression or improvement, cases in index order."""
    out = []
    for e in entries:
        for f in e.get(key, []):
            out.append((e["case"], e["folder"], f"{f['status']}: {f['name']}: baseline "
                        f"{_g(f['baseline'])}, now {_g(f['now'])}, tolerance {_g(f['tolerance'])}"))
    return out


def _md_escape(s: str) -> str:
    return s.replace("|", "\\|")


def render_markdown(entries: list) -> str:
    n_pass = sum(e["verdict"] == "pass" for e in entries)
    lines = ["# lbde reports", "", f"{n_pass} of {len(entries)} cases pass.", ""]
    reg, imp = figure_lines(entries, "regressions"), figure_lines(entries, "improvements")
    lines += [f"## Regressions against the baselines ({len(reg)})", ""]
    lines += [f"- **{c}** ([report]({f}/report.html)) {t}" for c, f, t in reg] or ["none"]
    lines += ["", f"## Improvements beyond tolerance: the baselines can be tightened ({len(imp)})", ""]
    lines += [f"- **{c}** ([report]({f}/report.html)) {t}" for c, f, t in imp] or ["none"]
    lines += ["", "## Cases", "",
              "| kind | case | title | verdict | thresholds passed | baseline | mode | generated | report |",
              "|---|---|---|---|---|---|---|---|---|"]
    for e in entries:
        lines.append(f"| {e['kind']} | {e['case']} | {_md_escape(e['title'])} | "
                     f"**{e['verdict'].upper()}** | {e['n_pass']}/{e['n_thr']} | {e['baseline']} | "
                     f"{e['mode']} | {e['generated']} | "
                     f"[html]({e['folder']}/report.html) · [md]({e['folder']}/report.md) |")
    return "\n".join(lines) + "\n"


def render_html(entries: list) -> str:
    n_pass = sum(e["verdict"] == "pass" for e in entries)
    css = ("body{font-family:system-ui,sans-serif;max-width:70em;margin:2em auto;padding:0 1em}"
           "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:.3em .6em}"
           "th{background:#eee}.pass{color:#1a7f37;font-weight:bold}"
           ".fail{color:#c62828;font-weight:bold}")
    rows = []
    sections = []
    for title, key, cls in (("Regressions against the baselines", "regressions", "fail"),
                            ("Improvements beyond tolerance: the baselines can be tightened",
                             "improvements", "pass")):
        items = figure_lines(entries, key)
        lis = "".join(f"<li><b>{html.escape(c)}</b> (<a href='{html.escape(f)}/report.html'>report"
                      f"</a>) <span class='{cls}'>{html.escape(t)}</span></li>" for c, f, t in items)
        sections.append(f"<h2>{html.escape(title)} ({len(items)})</h2>"
                        + (f"<ul>{lis}</ul>" if items else "<p>none</p>"))
    for e in entries:
        v = "pass" if e["verdict"] == "pass" else "fail"
        f = html.escape(e["folder"])
        rows.append(f"<tr><td>{html.escape(e['kind'])}</td><td>{html.escape(e['case'])}</td>"
                    f"<td>{html.escape(e['title'])}</td><td class='{v}'>{v.upper()}</td>"
                    f"<td>{e['n_pass']}/{e['n_thr']}</td><td>{html.escape(e['baseline'])}</td>"
                    f"<td>{html.escape(e['mode'])}</td>"
                    f"<td>{html.escape(e['generated'])}</td>"
                    f"<td><a href='{f}/report.html'>html</a> · <a href='{f}/report.md'>md</a></td></tr>")
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>lbde reports</title>"
            f"<style>{css}</style></head><body><h1>lbde reports</h1>"
            f"<p>{n_pass} of {len(entries)} cases pass.</p>" + "".join(sections)
            + "<h2>Cases</h2><table><tr><th>kind</th><th>case</th>"
            "<th>title</th><th>verdict</th><th>thresholds passed</th><th>baseline</th><th>mode</th>"
            "<th>generated</th><th>report</th></tr>" + "".join(rows) + "</table></body></html>\n")


def write_index(reports_root) -> Path:
    """Write index.md and index.html into reports_root; return the index.html path."""
    root = Path(reports_root)
    root.mkdir(parents=True, exist_ok=True)
    entries = collect(root)
    (root / "index.md").write_text(render_markdown(entries))
    out = root / "index.html"
    out.write_text(render_html(entries))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reports", required=True, help="reports root folder")
    args = ap.parse_args(argv)
    print(write_index(args.reports))
    return 0


if __name__ == "__main__":
    sys.exit(main())
