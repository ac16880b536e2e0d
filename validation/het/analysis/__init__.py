"""Erosion measurements and fits for the Hole Erosion Test (HET) validation.

Paper: F. Lominé, L. Sibille, D. Marot, 'A coupled discrete element - lattice Boltzmann method to
investigate internal erosion in soil', Proc. 2nd International Symposium on Computational
Geomechanics (ComGeo II), Cavtat-Dubrovnik, 2011; sections 2.4 and 3 (eqs. 9 and 10, Figs. 4-7).

Modules:
    linefit    least-squares straight line with the covariance of its coefficients (numpy)
    rundata    load one HET run directory (summary.json, het_meta.json, timeseries.csv, ...)
    erosion    eroded fraction Me/M0, erosion rate per unit pipe area, times to a fraction, tau (eq. 10)
    diameter   solid-fraction profile phi(y) across the sample and the mean hole diameter D(t)
    law        least-squares fit of the erosion law rate = k_d (tau - tau_c) (eq. 9)
    bonelli    the analytic 2D-slot HET solution (Bonelli & Brivois 2008), for tests and overlays
    pipeline   analyse_run(): every measurement of one run, as one object
    findings   the paper's findings (a)-(e), each checked against a set of runs (single-run report)
    measure    the measurements the verdicts judge: M_s, dP_s, rate windows, the fit window, the fits
    verdicts   the findings as exact and equivalence tests over the seeds of an ensemble
"""
