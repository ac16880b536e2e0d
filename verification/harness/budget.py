"""Error budget of each judged figure: discretization, iteration and round-off error side by side.

ASME V&V 20-2009 (sec. 2-4, numerical uncertainty) and Roy & Oberkampf, Verification and Validation
in Scientific Computing (2010), ch. 7-8, separate the numerical error of a figure into its
discretization error (the mesh), its iteration error (a steady run stopped before it settled) and
its round-off error (finite precision), and require the iteration and round-off errors to be far
below the discretization error before a figure and its observed order are used.

    b = Budget()
    b.add("(a) L2 error at lx/2", N, value, discretization=err, source="analytic",
          iteration=it, roundoff=ro)          # ro None: not measured for this figure
    b.add("(b) contact duration error", N, e, discretization=e, source="analytic",
          iteration=None, roundoff=ro)        # a transient figure: its iteration error is "n/a: transient"
    case.variants.append(b.variant())         # the table, one row per figure
    case.thresholds.append(b.threshold())     # fails when an iteration error is out of budget
                                              # (over the figures with one; roundoff_threshold() too)

Each figure's iteration error is allowed ITERATION_FRACTION (1 %) of its discretization error, or an
absolute floor near round-off where the discretization error is itself zero in exact arithmetic (a
quantity the scheme conserves or imposes exactly: a column flux, an inlet value); the threshold is
max over figures of iteration error / allowance <= 1.

Where no analytic reference exists, the discretization error comes from Richardson extrapolation
and Roache's grid convergence index (Roache, Verification and Validation in Computational Science and
Engineering, 1998, ch. 5; Roache, J. Fluids Eng. 116 (1994) 405): gci().
"""
from __future__ import annotations

import math

from . import thresholds as th

ITERATION_FRACTION = 0.01  # ASME V&V 20 / Roy & Oberkampf: iteration error far below discretization error
ROUNDOFF_PERTURBATION = 1e-14  # relative perturbation of the driving input of a round-off run (~45 ulp)
DOUBLE_EPS = 2.220446049250313e-16  # IEEE 754 double machine epsilon (2^-52)
TRANSIENT = "n/a: transient"  # iteration error of a transient figure: no iteration to a steady state
CARRY_FACTOR = 2  # a carried run: the steady run repeated for this many times its step count
ESTIMATE_MIN_RATIO = 0.1  # the solver's estimate may understate the measured remaining change by at most 10x
MEASURED_FLOOR = 100 * 2.220446049250313e-16  # a measured change below ~100 ulp is round-off: no estimate judged


def richardson(f_fine: float, f_medium: float, ratio: float, order: float) -> float:
    """Richardson extrapolant f_inf = f_1 + (f_1 - f_2) / (r^p - 1) (Roache 1998, eq. 5.4.1)."""
    return f_fine + (f_fine - f_medium) / (ratio**order - 1.0)


def gci(f_fine: float, f_medium: float, ratio: float, order: float, safety: float = 1.25) -> float:
    """Fine-grid GCI = Fs |(f_2 - f_1) / f_1| / (r^p - 1), relative (Roache 1998, eq. 5.6.1);
    Fs = 1.25 for a three-grid study with observed p, 3 for two grids."""
    return safety * abs((f_medium - f_fine) / f_fine) / (ratio**order - 1.0)


def tail_estimate(values) -> tuple:
    """Remaining change of a sampled sequence (equal intervals) from the geometric rate of its
    successive changes: (remaining, rate); remaining = |d_k| r / (1 - r), r the larger of the last
    two ratios |d_k / d_k-1| (Ferziger & Peric 2002, sec. 5.7); 10 |d_k| when r >= 1 (the rule of
    solver/sim/steady_monitor.cpp)."""
    v = [float(x) for x in values]
    if len(v) < 4:
        return math.inf, math.nan
    d = [abs(b - a) for a, b in zip(v, v[1:])]
    ratios = [d[k] / d[k - 1] if d[k - 1] > 0 else math.nan for k in range(len(d) - 2, len(d))]
    r = max(ratios) if all(math.isfinite(x) for x in ratios) else math.nan
    if math.isfinite(r) and r < 1.0:
        return d[-1] * r / (1.0 - r), r
    return 10.0 * d[-1], r


def steady_iteration_error(summary: dict, key: str = "iteration_error") -> float:
    """The solver's estimate of a steady run's iteration error (summary.json steady_check, relative
    to the watched quantity's scale); inf when it has none."""
    e = (summary.get("steady_check") or {}).get(key) or {}
    v = e.get("estimate")
    return math.inf if v is None else float(v)


class Budget:
    def __init__(self, fraction: float = ITERATION_FRACTION):
        self.fraction, self.rows = fraction, []

    def add(self, figure: str, n, value: float, discretization: float, source: str, iteration: float | None,
            roundoff: float | None = None, floor: float = 0.0, exact: bool = False,
            double_floor: float | None = None, measured: float | None = None) -> dict:
        """One figure: its value, its discretization error (and where it comes from), its estimated
        iteration error, its round-off floor (None: not measured) and the absolute floor of its
        iteration allowance (for figures exact in exact arithmetic). exact: the figure is a deviation
        from a value the scheme reproduces exactly (discretization error 0), so the figure itself is
        iteration error plus round-off: its iteration error is at most |figure| + round-off floor,
        which replaces the estimate where smaller (the estimate itself sits at round-off there).
        iteration None: a transient figure (no iteration to a steady state): the row says TRANSIENT
        and the threshold leaves it out; a string: the same with that reason ("n/a: closed form").
        double_floor: for a figure that is itself round-off (an exact conservation, a symbol
        comparison), the double-precision floor it is compared with (e.g. DOUBLE_EPS x the number
        of terms summed): the row shows figure / double floor.
        measured: the figure's change when its run is carried on to CARRY_FACTOR x its steps
        (carried_settings), relative like the estimate: the iteration error measured, not
        extrapolated; the row then shows it beside the estimate, against the allowance."""
        if iteration is None or isinstance(iteration, str):
            row = {"N": n, "figure": figure, "value": float(value), "discretization_error": float(discretization),
                   "discretization from": source, "iteration_error": iteration or TRANSIENT,
                   "roundoff_floor": None if roundoff is None else float(roundoff)}
            if double_floor is not None:
                row["double floor"] = float(double_floor)
                row["figure / double floor"] = abs(float(value)) / double_floor
            self.rows.append(row)
            return row
        estimate = float(iteration)
        if exact:
            iteration = min(estimate, abs(value) + (roundoff or 0.0))
        allowance = max(self.fraction * abs(discretization), floor)
        ratio = iteration / allowance if allowance > 0 else math.inf
        row = {"N": n, "figure": figure, "value": float(value), "discretization_error": float(discretization),
               "discretization from": source, "iteration_error": float(iteration),
               "iteration estimate (solver)": estimate,
               "roundoff_floor": None if roundoff is None else float(roundoff),
               "iteration allowance": allowance, "iteration / allowance": ratio,
               "iteration / discretization": iteration / abs(discretization) if discretization else None,
               "within budget": bool(ratio <= 1.0)}
        if double_floor is not None:
            row["double floor"] = float(double_floor)
            row["figure / double floor"] = abs(float(value)) / double_floor
        if measured is not None:
            row[f"iteration measured (run carried to {CARRY_FACTOR}x)"] = float(measured)
            row["measured / allowance"] = float(measured) / allowance if allowance > 0 else math.inf
            row["estimate / measured"] = estimate / float(measured) if measured > MEASURED_FLOOR else None
        self.rows.append(row)
        return row

    def measured_rows(self) -> list:
        """The rows whose run was carried on (a measured iteration error)."""
        return [r for r in self.steady_rows() if "measured / allowance" in r]

    def measured_threshold(self) -> dict:
        """The iteration error measured by carrying runs on, within the same allowance as the estimate."""
        rows = self.measured_rows()
        return th.at_most(f"error budget: max over {len(rows)} figures of carried runs of the measured iteration error "
                          f"(change over {CARRY_FACTOR}x the steps) / allowance",
                          max((r["measured / allowance"] for r in rows), default=math.nan), 1.0)

    def estimate_threshold(self) -> dict:
        """The solver's estimate is honest: over the carried runs whose change is above round-off
        (MEASURED_FLOOR), min of estimate / measured >= ESTIMATE_MIN_RATIO."""
        v = [r["estimate / measured"] for r in self.measured_rows() if r["estimate / measured"] is not None]
        return th.at_least(f"error budget: min over {len(v)} figures of carried runs (change > {MEASURED_FLOOR:.2g}) of the "
                           f"solver's iteration estimate / the measured change", min(v, default=math.nan),
                           ESTIMATE_MIN_RATIO)

    def variant(self, name: str = "Error budget of the judged figures",
                perturbation: str = f"{ROUNDOFF_PERTURBATION:g}", roundoff: str | None = None) -> dict:
        """The table; roundoff: how this case's round-off floors were measured, where not by the
        perturbed-input run the default text says."""
        ro = roundoff or ("|figure - figure of a run with its driving input perturbed by "
                          f"{perturbation} (relative), same steps|")
        it = (f"iteration allowance = max({self.fraction:g} x discretization error, floor)" if self.steady_rows()
              else "iteration error n/a: no iteration to a steady state")
        return {"name": f"{name} ({it}; round-off floor = {ro})", "rows": self.rows}

    def steady_rows(self) -> list:
        """The rows with an iteration error (not transient)."""
        return [r for r in self.rows if not isinstance(r["iteration_error"], str)]

    def worst(self) -> float:
        return max((r["iteration / allowance"] for r in self.steady_rows()), default=math.nan)

    def threshold(self) -> dict:
        return th.at_most(f"error budget: max over {len(self.steady_rows())} figures of iteration error / "
                          f"max({self.fraction:g} x discretization error, floor)", self.worst(), 1.0)

    def roundoff_threshold(self) -> dict:
        """Round-off far below the discretization error too: max round-off / (1 % x discretization
        error) over the figures with a round-off run and a discretization error (a figure exact in
        exact arithmetic is itself round-off: its own threshold judges it)."""
        v = [r["roundoff_floor"] / (self.fraction * abs(r["discretization_error"])) for r in self.rows
             if r["roundoff_floor"] is not None and r["discretization_error"]]
        return th.at_most(f"error budget: max over {len(v)} figures with a round-off run of round-off floor / "
                          f"({self.fraction:g} x discretization error)", max(v, default=math.nan), 1.0)


STEADY_KEYS = ("run.steady_tol", "run.check_every", "run.max_steps", "run.steady_quantity")


def fixed_step_settings(run, scene: dict, settings: dict) -> tuple:
    """(settings, unsets) that repeat a steady run as a fixed-step run of the same step count (a
    round-off run must not stop elsewhere: its difference would hold iteration error too): the
    steady keys of the scene file (scene: runner.read_scene) unset, those of settings dropped."""
    s = {k: v for k, v in settings.items() if k not in STEADY_KEYS}
    s["run.steps"] = int(run.summary["steps"])
    return s, tuple(k for k in STEADY_KEYS if k.split(".", 1)[1] in scene.get("run", {}))


def carried_settings(run, scene: dict, settings: dict, factor: int = CARRY_FACTOR) -> tuple:
    """(settings, unsets) that repeat a steady run as a fixed-step run of factor x its step count:
    its figure's change over the extra steps measures the iteration error the stop left (a constant
    drift included: the extra steps are as many as the run took)."""
    s, unsets = fixed_step_settings(run, scene, settings)
    s["run.steps"] = factor * int(run.summary["steps"])
    return s, unsets


def l2_iteration_error(run, u_ref) -> float:
    """Estimated iteration error of a relative L2 error ||u - u_ref|| / ||u_ref|| of a steady run:
    it moves by at most ||du||_2 / ||u_ref||_2 <= max|du| / rms(u_ref), i.e. the velocity field's
    estimate (relative to max|u|, summary.json steady_check.iteration_error_fields) x max|u| /
    rms(u_ref); inf without an estimate."""
    import numpy as np
    f = run.fields
    u_max = float(np.max(np.hypot(f.ux, f.uy)))
    rms = float(np.sqrt(np.mean(np.asarray(u_ref, dtype=float) ** 2)))
    return steady_iteration_error(run.summary, "iteration_error_fields") * u_max / rms


def envelope_tail_estimate(values, group: int = 2) -> tuple:
    """Remaining change of a sampled sequence that converges while oscillating (the period means
    of a force ringing with a slowly damped acoustic mode): the envelope E_j = max |d| over groups of
    `group` successive changes (from the last one back), its geometric rate r = the larger of the
    last two ratios E_j / E_j-1, and remaining <= group x E_last x r / (1 - r) (each later group
    adds at most group x its envelope); 10 x group x E_last when r >= 1. (remaining, rate)."""
    v = [float(x) for x in values]
    d = [abs(b - a) for a, b in zip(v, v[1:])]
    env = [max(d[len(d) - (j + 1) * group:len(d) - j * group]) for j in range(len(d) // group)][::-1]
    if len(env) < 3:
        return math.inf, math.nan
    ratios = [env[k] / env[k - 1] if env[k - 1] > 0 else math.nan for k in (len(env) - 2, len(env) - 1)]
    r = max(ratios) if all(math.isfinite(x) for x in ratios) else math.nan
    if math.isfinite(r) and r < 1.0:
        return group * env[-1] * r / (1.0 - r), r
    return 10.0 * group * env[-1], r
