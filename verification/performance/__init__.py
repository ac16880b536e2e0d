"""The performance case (case.py): lbde_bench (bench.py) and runs through lbde run (user_runs.py)."""
