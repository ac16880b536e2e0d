"""The single-run HET report by concern: common helpers, figures, tables, prose (validation/het/report.py
assembles them and renders through the harness's report writer)."""
