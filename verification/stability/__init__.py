"""The stability case (case.py) and its three studies: maps, hard_cases, divergence_cost."""
