"""One verification (or performance) case: what it states, what its body fills in, and its report.

A case.py is literate: its docstring describes the physics, the reference and the thresholds; its
named threshold constants sit next to the reference they check; its body runs the solver and fills
the case in; the harness does the rest:

    CASE = Case("poiseuille", TITLE, REFERENCE, doc=__doc__, baseline=bl.Policy(path=...))

    def body(case):                       # case.lbde, case.work, case.mode, case.threads, ...
        ...
        case.thresholds.append(th.at_most("...", err, LIMIT))
        case.add_figure("profile.png", fig, "caption")
        case.parameters, case.variants, case.notes = ...

    if __name__ == "__main__":
        sys.exit(CASE.main(body))

main() parses the command line shared by every case (cli.py), calls body(case), compares the
figures with the committed baseline for the mode (baseline.py), writes the report (write()) and
prints one verdict line per threshold and one line per figure worse or better than its baseline;
it returns the exit status: 0 iff every threshold passes and no figure is worse than its baseline
beyond its tolerance. A crash or a solver failure is a failing case that still writes its report.
"""
from __future__ import annotations

import shutil
import sys
import tempfile
import traceback
from pathlib import Path

from . import cli, figures, report, runner, thresholds


class Case:
    def __init__(self, name: str, title: str, reference: dict, doc: str = "", baseline=None,
                 kind: str = "verification", completion: str = "case ran to completion (1 = yes)"):
        self.name, self.title, self.reference, self.doc = name, title, reference, doc
        self.baseline, self.kind, self.completion = baseline, kind, completion
        self.args = None
        self.clear()

    def clear(self) -> None:
        """What a body fills in (emptied again before a failing report)."""
        self.parameters: dict = {}
        self.variants: list = []
        self.thresholds: list = []
        self.notes: list = []
        self.figures: list = []   # [{"file", "caption"}] in report order
        self.pngs: dict = {}      # file -> PNG bytes

    # ---- the run's context (from the command line) ----------------------------------------
    @property
    def mode(self) -> str:
        return self.args.mode

    @property
    def lbde(self) -> Path:
        return self.args.lbde

    @property
    def work(self) -> Path:
        return self.args.work

    @property
    def threads(self):
        return self.args.threads

    @property
    def extended(self) -> bool:
        return self.args.extended

    @property
    def reports(self):
        return self.args.reports

    @property
    def folder(self) -> Path:
        """The case's report folder, REPORTS/<kind>/<name>/."""
        return Path(self.args.reports) / self.kind / self.name

    # ---- what the body adds ----------------------------------------------------------------
    def add_figure(self, name: str, fig, caption: str) -> None:
        """Render a matplotlib figure as name (a PNG in the report folder) with its caption."""
        self.pngs[name] = figures.png_bytes(fig)
        self.figures.append({"file": name, "caption": caption})

    def result(self) -> dict:
        """result.json of the case (report.py's schema), verdict from the thresholds."""
        return report.make_result(self.name, self.title, self.reference, self.parameters,
                                  self.variants, self.thresholds, self.figures,
                                  self.args.mode if self.args else "", kind=self.kind)

    def write(self, result: dict | None = None) -> Path:
        """Write result.json, report.md, report.html and the figures; return the report folder."""
        return report.write_report(result or self.result(), self.pngs, self.args.reports, self.notes)

    def fail(self, exc: BaseException) -> None:
        """The body did not complete: a failing report saying why."""
        self.clear()
        self.thresholds.append(thresholds.equal_to(self.completion, 0.0, 1.0))
        self.notes.append(f"The case did not complete: {type(exc).__name__}: {exc}")

    # ---- the command line -------------------------------------------------------------------
    def main(self, body, argv=None) -> int:
        self.args = args = cli.parse_args(self.doc.strip().splitlines()[0] if self.doc else self.title,
                                          argv)
        tmp = None
        if args.work:
            args.work = Path(args.work).resolve()
            args.work.mkdir(parents=True, exist_ok=True)
        else:
            tmp = tempfile.mkdtemp(prefix=f"lbde-{self.name}-")
            args.work = Path(tmp)
        try:
            args.lbde = runner.lbde_path(args.lbde)
            body(self)
        except Exception as exc:  # a crash or solver failure is a failing case, with a report
            traceback.print_exc()
            self.fail(exc)
        finally:
            if tmp:
                shutil.rmtree(tmp, ignore_errors=True)
        result = self.result()
        base_lines = cli.apply_baseline(self.name, result, self.baseline, cli.baseline_mode(args),
                                        args.baseline, args.update_baseline)
        folder = self.write(result)
        for t in result["thresholds"]:
            print(f"[{self.name}] {thresholds.verdict_line(t)}")
        for line in base_lines:
            print(f"[{self.name}] {line}")
        print(f"[{self.name}] verdict {result['verdict'].upper()} -> {folder / 'report.html'}")
        sys.stdout.flush()
        return 0 if result["verdict"] == "pass" else 1
