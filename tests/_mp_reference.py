"""Independent 40-digit references shared by the conditioning tests (mpmath; no mocapfda code)."""

from __future__ import annotations

import mpmath as mp

__all__ = ["exact_penalty"]


def exact_penalty(breaks, norder, nderiv):
    """int D^m B_i D^m B_j for D^m of order-k B-splines with m = k - 2, in 40 digits (an mpmath matrix).

    The float penalty's own rounding (eps ||R|| per entry, blind to R's null space) moves the exact solution
    of the float inputs by up to eps cond(B) from the minimiser of the criterion itself, which smooth_basis
    reaches above cond 1e4 (rfda/_twofold.py). Here independently: de Boor's derivative formula applied m
    times to the identity, then the piecewise-linear D^m B's integrated in closed form (hats' Gram matrix).
    """
    assert nderiv == norder - 2
    k = norder
    with mp.workdps(40):
        t = [mp.mpf(float(v)) for v in [breaks[0]] * (k - 1) + list(breaks) + [breaks[-1]] * (k - 1)]
        n = len(t) - k
        dmat = mp.eye(n)
        for r in range(1, nderiv + 1):
            order, tr = k - r + 1, t[r - 1 : len(t) - (r - 1)]
            rows = dmat.rows
            new = mp.matrix(rows - 1, n)
            for i in range(1, rows):
                a = (order - 1) / (tr[i + order - 1] - tr[i])
                for j in range(n):
                    new[i - 1, j] = a * (dmat[i, j] - dmat[i - 1, j])
            dmat = new
        tq = t[nderiv : len(t) - nderiv]  # the hats' knots: hat i rises on [tq[i], tq[i+1]], falls to tq[i+2]
        nq = dmat.rows
        gram = mp.matrix(nq, nq)
        for i in range(nq):
            gram[i, i] = (tq[i + 2] - tq[i]) / 3
            if i + 1 < nq:
                gram[i, i + 1] = gram[i + 1, i] = (tq[i + 2] - tq[i + 1]) / 6
        return dmat.T * gram * dmat
