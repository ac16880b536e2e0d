"""lbde verification harness: run the solver, analyse its output, write reports.

Modules:
    case        Case: a case's parameters, variants, thresholds, figures and notes; main() runs its
                body and writes its report (every verification/<case>/case.py is one)
    runner      run `lbde run SCENE --out DIR --set k=v ...`, load its outputs (read_csv: the one
                reader of lbde's CSV files), run_raw for runs whose exit status is the subject
    dem         DEM helpers shared by the DEM cases (impacts, particle series, mass conventions)
    analysis    error norms, observed order of accuracy, linear fits
    thresholds  named acceptance checks (value, limit, pass)
    figures     matplotlib helpers (profiles, convergence, work-precision)
    report      result.json + report.md + self-contained report.html
    baseline    committed per-case baselines of the figures, regression tolerances, the gate
                (compare, update; `baseline.py update|check --reports DIR` from written reports)
    gate_selftest  shows on a real case that a baseline stricter than the solver fails it
    index       reports/index.md and reports/index.html over every result.json
    cli         the command line shared by every verification case
"""
from .case import Case  # noqa: F401
