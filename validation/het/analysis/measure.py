"""The measurements of one HET run that the verdicts (verdicts.py) judge, fixed before any run
(issue 26, item 1); every rule is a named constant here, none is tuned on results.

    Me(t)      mass that reached the outlet sink (timeseries removed_mass), as the paper;
    M_s(t)     mass of the grains whose centre lies inside the sample [x_in, x_out] (particle series);
               its loss M_s(0) - M_s(t) gives the rate of eq. 9 and finding (c), measured where D is;
    lag        t_Me(q) - t_Ms(q) at q = 0.25 of the loss: the transport time across the outlet chamber;
    D(t)       hole diameter from the solid-fraction profile (diameter.py) at the snapshots;
    dP_s(t)    measured pressure drop across the sample: mean pressure over the hole's cross-section
               |y - y_axis| <= D/2 (fluid nodes) at x_in minus that at x_out (pressure_columns.csv);
               without that file the imposed dP (flagged "imposed");
    tau        R dP_s / L, R = D/2 (paper eq. 10, with the measured drop);
    windows    non-overlapping windows of WINDOW_FRACTION of the active period (onset to 95 % of the
               final loss), each a whole number of snapshot intervals, from the erosion onset (the first
               snapshot with a loss >= ONSET_FRACTION of M_s(0)); per window: rate = dM_s / (A dt)
               (A = 2 L thickness), the mean D and tau of its snapshots, the largest u/C of the
               timeseries rows inside it (column max_mach: u_max / C, the paper's M);
    fit window from the first window to the rate's peak, or to the last window before D/H > 0.75,
               or to the last window before u/C > MACH_MAX, whichever comes first: whole windows, never
               point by point (the paper: the first, increasing part, D/H <= 0.75; M <= 0.1);
    fits       on the fit window: the line rate = k_d (tau - tau_c) (OLS, no trimming) with 95 %
               intervals from a moving-block bootstrap over the windows; the power law
               rate = k (tau - tau_c)^m (least squares); the HET interpretation model of Bonelli &
               Brivois (2008) fitted to D(t) (bonelli.py).
Times are the timeseries' and snapshots' own `time` columns (the LB step may vary in time).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import erosion, linefit
from .rundata import Run, read_csv

ONSET_FRACTION = 0.01     # erosion has started: the sample lost 1 % of its mass
WINDOW_FRACTION = 0.05    # a rate window spans 1/20 of the active period (about 5 % of the grains)
ACTIVE_END = 0.95         # the active period ends at 95 % of the final loss
MAX_D_OVER_H = 0.75       # paper section 3: tau by eq. 10 while D/H <= 0.75
MACH_MAX = 0.1            # paper section 2.2: M = v_max / C <= 0.1
MIN_FIT_WINDOWS = 3       # a line needs 3 windows, the power law 4
BOOT_RESAMPLES = 1000
BOOT_LEVEL = 0.95
LAG_LEVEL = 0.25          # lag between Me and M_s measured at this fraction of each one's total
END_SHARE = 0.10          # finding (c): the last 10 % of M_s
RESIDUE_GAP = 0.01        # a grain touches a wall: gap to it below 1 % of r_mean (the bond tolerance)


@dataclass
class LineFit:
    ok: bool
    reason: str = ""
    k_d: float = float("nan")
    tau_c: float = float("nan")
    r2: float = float("nan")
    k_d_lo: float = float("nan")
    k_d_hi: float = float("nan")
    tau_c_lo: float = float("nan")
    tau_c_hi: float = float("nan")
    n: int = 0


@dataclass
class PowerFit:
    ok: bool
    reason: str = ""
    k: float = float("nan")
    tau_c: float = float("nan")
    m: float = float("nan")
    n: int = 0


@dataclass
class Measurement:
    t_snap: np.ndarray
    ms: np.ndarray               # M_s at the snapshots [kg]
    loss: np.ndarray             # M_s(0) - M_s [kg]
    count_in: np.ndarray         # grains inside the sample at the snapshots
    D: np.ndarray                # [m]
    dps: np.ndarray              # dP_s at the snapshots [Pa]
    dps_source: str              # "measured" or "imposed"
    tau: np.ndarray              # R dP_s / L at the snapshots [Pa]
    onset_index: int | None
    win_t0: np.ndarray = field(default_factory=lambda: np.zeros(0))
    win_t1: np.ndarray = field(default_factory=lambda: np.zeros(0))
    win_rate: np.ndarray = field(default_factory=lambda: np.zeros(0))
    win_D: np.ndarray = field(default_factory=lambda: np.zeros(0))
    win_tau: np.ndarray = field(default_factory=lambda: np.zeros(0))
    win_mach: np.ndarray = field(default_factory=lambda: np.zeros(0))
    win_load: dict = field(default_factory=dict)   # other candidate loadings per window
    fit_end: int = -1            # fit window = windows [0, fit_end]
    fit_end_reason: str = ""
    line: LineFit = field(default_factory=lambda: LineFit(False, "no windows"))
    power: PowerFit = field(default_factory=lambda: PowerFit(False, "no windows"))
    bonelli: dict = field(default_factory=dict)
    spearman_rate_D: float = float("nan")
    spearman_rate_D_unstopped: float = float("nan")  # the same to D/H > 0.75 or u/C > MACH_MAX, past the peak
    peak_rate: float = float("nan")
    end_rate: float = float("nan")           # mean rate over the last END_SHARE of M_s
    lag: float | None = None                 # t_Me(LAG_LEVEL) - t_Ms(LAG_LEVEL) [s]
    left_last_quarter: bool | None = None    # a grain left the sample over [3T/4, T]
    residue_on_walls: bool | None = None     # every grain left in the box touches a wall

    @property
    def fit_mask(self) -> np.ndarray:
        m = np.zeros(self.win_rate.size, dtype=bool)
        m[: self.fit_end + 1] = True
        return m


def grain_masses(run: Run, radius: np.ndarray) -> np.ndarray:
    m = run.meta
    return float(m["rho_s"]) * math.pi * np.asarray(radius) ** 2 * float(m["thickness"])  # disk mass convention


def sample_mass(run: Run):
    """(t, M_s, count) at the snapshots: the grains whose centre lies in [x_in, x_out]."""
    x_in, x_out = float(run.meta["x_in"]), float(run.meta["x_out"])
    t, ms, cnt = [], [], []
    for s in run.snapshots:
        inside = (s.x >= x_in) & (s.x <= x_out)
        t.append(s.time)
        ms.append(float(np.sum(grain_masses(run, s.radius[inside]))))
        cnt.append(int(inside.sum()))
    return np.array(t, float), np.array(ms, float), np.array(cnt, int)


def pressure_drop(path: Path, t_snap, D, y_axis: float, h: float):
    """dP_s at the snapshot times from pressure_columns.csv (stations 0 = x_in, 1 = x_out): the mean
    p of the fluid nodes with |y - y_axis| <= max(D/2, h/2) at each station, the drop between them."""
    c = read_csv(path)
    times = np.unique(c["time"])
    if times.size == 0 or t_snap.size == 0:
        return np.full(t_snap.shape, np.nan)
    D_at = np.interp(times, t_snap, D)
    order = np.searchsorted(times, c["time"])
    out = np.full(times.size, np.nan)
    half = np.maximum(0.5 * D_at[order], 0.5 * h)
    band = (np.abs(c["y"] - y_axis) <= half) & (c["fluid"] > 0.5)
    for k in range(times.size):
        rows = order == k
        means = []
        for st in (0, 1):
            sel = rows & band & (c["station"] == st)
            means.append(float(np.mean(c["p"][sel])) if sel.any() else np.nan)
        out[k] = means[0] - means[1]
    ok = np.isfinite(out)
    if not ok.any():
        return np.full(t_snap.shape, np.nan)
    return np.interp(t_snap, times[ok], out[ok])


def _time_to(t, y, level):
    k = np.flatnonzero(np.asarray(y) >= level)
    return float(t[k[0]]) if k.size else None


def block_bootstrap(x, y, fit, resamples=BOOT_RESAMPLES, seed=0):
    """Moving-block bootstrap over consecutive windows (block length round(n^(1/3)), Kuensch 1989):
    fit(x, y) -> tuple of floats, percentile intervals of each; resamples where fit fails are dropped."""
    n = x.size
    b = max(1, int(round(n ** (1.0 / 3.0))))
    rng = np.random.default_rng(seed)
    starts_max = n - b + 1
    vals = []
    for _ in range(resamples):
        st = rng.integers(0, starts_max, size=int(math.ceil(n / b)))
        ix = np.concatenate([np.arange(s, s + b) for s in st])[:n]
        try:
            v = fit(x[ix], y[ix])
        except (ArithmeticError, ValueError):
            continue
        if all(math.isfinite(u) for u in v):
            vals.append(v)
    if not vals:
        return None
    a = np.array(vals)
    q = 100.0 * (1.0 - BOOT_LEVEL) / 2.0
    return np.percentile(a, [q, 100.0 - q], axis=0)


def _line(x, y):
    f = linefit.linear(x, y)
    return f.c1, -f.c0 / f.c1 if f.c1 != 0 else float("nan")  # eq. 9 as rate = c0 + c1 tau: k_d, tau_c


def fit_line(tau, rate, seed=0) -> LineFit:
    n = tau.size
    if n < MIN_FIT_WINDOWS:
        return LineFit(False, f"{n} windows in the fit window (need >= {MIN_FIT_WINDOWS})", n=n)
    if np.ptp(tau) == 0:
        return LineFit(False, "tau constant over the fit window", n=n)
    f = linefit.linear(tau, rate)
    if not f.c1 > 0:
        return LineFit(False, f"slope k_d = {f.c1:.3g} not positive", k_d=f.c1, r2=f.r2, n=n)
    iv = block_bootstrap(tau, rate, _line, seed=seed)
    lo, hi = (iv[0], iv[1]) if iv is not None else ((np.nan, np.nan), (np.nan, np.nan))
    return LineFit(True, "", k_d=f.c1, tau_c=-f.c0 / f.c1, r2=f.r2, k_d_lo=float(lo[0]), k_d_hi=float(hi[0]),
                   tau_c_lo=float(lo[1]), tau_c_hi=float(hi[1]), n=n)


def fit_power(tau, rate, line: LineFit) -> PowerFit:
    """rate = k (tau - tau_c)^m, least squares (scipy curve_fit), 0 <= tau_c < the smallest tau (a
    critical stress is not negative; free, the intercept trades against m on a short noisy window),
    0.05 <= m <= 20 (m at a bound: the window does not determine it; it is reported as fitted)."""
    from scipy.optimize import curve_fit
    n = tau.size
    if n < MIN_FIT_WINDOWS + 1:
        return PowerFit(False, f"{n} windows (need >= {MIN_FIT_WINDOWS + 1})", n=n)
    if np.ptp(tau) == 0 or not np.any(rate > 0):
        return PowerFit(False, "tau constant or no positive rate", n=n)
    t_min, span = float(np.min(tau)), float(np.ptp(tau))
    top = t_min - 1e-6 * span
    bottom = 0.0
    if top <= bottom:
        return PowerFit(False, "the smallest tau of the window is not positive", n=n)

    def model(x, k, tc, m):
        return k * np.power(np.maximum(x - tc, 1e-300), m)  # rate = k (tau - tau_c)^m

    tc0 = line.tau_c if line.ok and bottom < line.tau_c < top else 0.5 * top
    k0 = line.k_d if line.ok else max(float(np.max(rate)), 1e-12) / span
    try:
        p, _ = curve_fit(model, tau, rate, p0=[max(k0, 1e-12), tc0, 1.0],
                         bounds=([0.0, bottom, 0.05], [np.inf, top, 20.0]), maxfev=20000)
    except (RuntimeError, ValueError) as exc:
        return PowerFit(False, f"no convergence ({exc.__class__.__name__})", n=n)
    return PowerFit(True, "", k=float(p[0]), tau_c=float(p[1]), m=float(p[2]), n=n)


def fit_bonelli(t, D, dps_mean, L, rho_d) -> dict:
    """D(t) = 2 R(t) of Bonelli & Brivois (2008), R = R_c + (R0 - R_c) exp((t - t0)/t_er), fitted on the
    fit window's snapshots (R_c >= 0: tau_c >= 0); k_d = rho_d L / (t_er dP_s), tau_c = R_c dP_s / L (2D slot, bonelli.py)."""
    from scipy.optimize import curve_fit
    if t.size < 4 or not (dps_mean > 0) or np.ptp(D) <= 0:
        return {"ok": False, "reason": "fewer than 4 snapshots, no growth or no pressure drop"}
    t0 = float(t[0])
    R = 0.5 * D

    def model(tt, r0, rc, ter):
        return rc + (r0 - rc) * np.exp((tt - t0) / ter)  # Bonelli & Brivois (2008), 2D slot

    span = float(t[-1] - t0) or 1.0
    try:
        with np.errstate(over="ignore", invalid="ignore"):  # trial t_er far below the window's span
            p, _ = curve_fit(model, t, R, p0=[float(R[0]), float(R[0]) * 0.5, span],
                             bounds=([0.0, 0.0, 1e-6 * span], [np.inf, np.inf, 1e3 * span]), maxfev=20000)
    except (RuntimeError, ValueError) as exc:
        return {"ok": False, "reason": f"no convergence ({exc.__class__.__name__})"}
    r0, rc, ter = (float(v) for v in p)
    return {"ok": True, "R0": r0, "R_c": rc, "t_er": ter, "t0": t0, "dP_s": float(dps_mean),
            "k_d": rho_d * L / (ter * dps_mean),        # t_er = rho_d L / (k_d dP), Bonelli & Brivois (2008)
            "tau_c": rc * dps_mean / L}                 # R_c = tau_c L / dP, Bonelli & Brivois (2008)


def window_edges(t_snap, loss, ms0, onset: int) -> list:
    """Snapshot indices bounding the non-overlapping rate windows, from the onset: each edge the first
    snapshot at or after the previous edge + W, W = WINDOW_FRACTION x the active period (at least one
    snapshot interval), so that the windows span equal times however the snapshots are spaced."""
    final = float(loss[-1])
    k95 = np.flatnonzero(loss >= ACTIVE_END * final)
    t_act = float(t_snap[k95[0]] - t_snap[onset]) if k95.size and final > 0 else 0.0
    w = WINDOW_FRACTION * t_act
    edges = [onset]
    while True:
        nxt = int(np.searchsorted(t_snap, t_snap[edges[-1]] + w - 1e-12 * max(1.0, abs(w)), side="left"))
        nxt = max(nxt, edges[-1] + 1)
        if nxt >= t_snap.size:
            break
        edges.append(nxt)
    return edges


def measure(run: Run, D: np.ndarray, seed: int = 0) -> Measurement:
    """Every measurement of the module docstring, for the snapshots' hole diameters D."""
    m = run.meta
    L, H, th = float(m["L"]), float(m["H"]), float(m["thickness"])
    dP = float(m["dP"])
    y_axis = float(m.get("y_axis", 0.5 * H))
    area = erosion.pipe_area(L, th)
    t_snap, ms, cnt = sample_mass(run)
    loss = ms[0] - ms if ms.size else ms
    pc = run.path / "pressure_columns.csv"
    h = float(m.get("h") or ((run.summary.get("scene") or {}).get("domain") or {}).get("h") or 0.0)
    if pc.is_file() and t_snap.size:
        dps, src = pressure_drop(pc, t_snap, D, y_axis, h), "measured"
    else:
        dps, src = np.full(t_snap.shape, dP), "imposed"
    tau = erosion.shear_stress(D, dps, L)  # paper eq. 10 with the measured drop
    ms0 = float(ms[0]) if ms.size else 0.0
    on = np.flatnonzero(loss >= ONSET_FRACTION * ms0) if ms0 > 0 else np.zeros(0, int)
    out = Measurement(t_snap, ms, loss, cnt, D, dps, src, tau, int(on[0]) if on.size else None)
    ts = run.timeseries
    t_ts = np.asarray(ts["time"], float)
    mach_ts = np.asarray(ts["max_mach"], float) if "max_mach" in ts else np.full(t_ts.shape, np.nan)
    # the lag of Me (outlet) behind M_s (sample)
    me = np.asarray(ts["removed_mass"], float)
    if ms0 > 0 and me.size and loss[-1] > 0 and me[-1] > 0:
        a = _time_to(t_snap, loss / loss[-1], LAG_LEVEL)
        b = _time_to(t_ts, me / me[-1], LAG_LEVEL)
        out.lag = (b - a) if a is not None and b is not None else None
    # residue and the last quarter
    T = float(m.get("T", t_ts[-1] if t_ts.size else 0.0))
    if t_snap.size:
        q = np.flatnonzero(t_snap >= 0.75 * T)
        if q.size and (t_snap[-1] >= 0.999 * T or run.summary.get("emptied")):
            out.left_last_quarter = bool(cnt[q[0]] > cnt[-1])
        elif run.summary.get("emptied"):
            out.left_last_quarter = False  # emptied before 3T/4: nothing left to leave
        last = run.snapshots[-1]
        gap = RESIDUE_GAP * 0.5 * run.mean_diameter()
        touch = (last.y - last.radius <= gap) | (H - last.y - last.radius <= gap)
        out.residue_on_walls = bool(last.x.size > 0 and np.all(touch))
    if out.onset_index is None:
        return out
    edges = window_edges(t_snap, loss, ms0, out.onset_index)
    if len(edges) < 2:
        return out
    e0, e1 = np.array(edges[:-1]), np.array(edges[1:])
    out.win_t0, out.win_t1 = t_snap[e0], t_snap[e1]
    out.win_rate = (loss[e1] - loss[e0]) / (area * (out.win_t1 - out.win_t0))  # rate per unit pipe area
    out.win_D = np.array([np.mean(D[a:b + 1]) for a, b in zip(e0, e1)])
    out.win_tau = np.array([np.mean(tau[a:b + 1]) for a, b in zip(e0, e1)])
    out.win_mach = np.array([np.max(mach_ts[(t_ts >= a) & (t_ts <= b)])
                             if np.any((t_ts >= a) & (t_ts <= b)) else np.nan
                             for a, b in zip(out.win_t0, out.win_t1)])
    C = float(m["cohesion_over_d"])
    out.win_load = {"tau": out.win_tau,
                    "tau_over_cohesion": out.win_tau * th / C if C > 0 else np.full(out.win_tau.shape, np.nan)}
    if "hydro_fx_total" in ts and "particles_active" in ts and C > 0:
        fx = np.abs(np.interp(0.5 * (out.win_t0 + out.win_t1), t_ts, ts["hydro_fx_total"]))
        n_act = np.interp(0.5 * (out.win_t0 + out.win_t1), t_ts, ts["particles_active"])
        out.win_load["drag_over_bond"] = fx / np.maximum(n_act, 1.0) / (C * run.mean_diameter())
    # the fit window: whole windows up to the first of the three ends
    nwin = out.win_rate.size
    peak = int(np.argmax(out.win_rate))
    out.peak_rate = float(out.win_rate[peak])
    big = np.flatnonzero(out.win_D / H > MAX_D_OVER_H)
    fast = np.flatnonzero(~(out.win_mach <= MACH_MAX) & np.isfinite(out.win_mach))
    ends = [(peak, "the rate's peak"), ((big[0] - 1) if big.size else nwin, "D/H > 0.75 next"),
            ((fast[0] - 1) if fast.size else nwin, f"u/C > {MACH_MAX:g} next")]
    out.fit_end, out.fit_end_reason = min(ends, key=lambda e: e[0])
    # companion of finding (c): a window that ends at the rate's peak rises by construction; the same
    # correlation up to the D/H or Mach end only
    last = min(ends[1][0], ends[2][0])
    out.spearman_rate_D_unstopped = erosion.spearman(out.win_rate[: last + 1], out.win_D[: last + 1])
    sel = out.fit_mask
    x, y = out.win_tau[sel], out.win_rate[sel]
    ok = np.isfinite(x) & np.isfinite(y)
    if not ok.all():
        out.line = LineFit(False, f"{int((~ok).sum())} windows without tau (no pressure or D)", n=int(sel.sum()))
    else:
        out.line = fit_line(x, y, seed=seed)
        out.power = fit_power(x, y, out.line)
    out.spearman_rate_D = erosion.spearman(out.win_rate[sel], out.win_D[sel])
    # mean rate over the last END_SHARE of M_s before emptying (or before T)
    final = float(loss[-1])
    if ms0 > 0 and final >= END_SHARE * ms0:
        k = np.flatnonzero(loss >= final - END_SHARE * ms0)[0]
        dt = float(t_snap[-1] - t_snap[k])
        out.end_rate = (final - float(loss[k])) / (area * dt) if dt > 0 else float("nan")
    # Bonelli & Brivois on the fit window's snapshots
    if sel.any():
        a, b = edges[0], edges[out.fit_end + 1] if out.fit_end + 1 < len(edges) else edges[-1]
        rho_d = float(m["M0"]) / (L * (H - float(m["d_h"])) * th)
        okd = np.isfinite(dps[a:b + 1])
        out.bonelli = fit_bonelli(t_snap[a:b + 1], D[a:b + 1], float(np.mean(dps[a:b + 1][okd])) if okd.any() else
                                  float("nan"), L, rho_d)
    return out
