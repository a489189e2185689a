"""R fda's line search (``stepchk``, ``stepit``), shared by monotone smoothing and registration.

R has one copy of these, used by ``smooth.monotone``, ``smooth.pos``, ``smooth.morph`` and
``register.fd``; mocapfda follows it step for step (same tests, same cubic interpolation, same
halving and doubling), so the optimisers reach R's iterates.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["stepchk", "stepit"]


def stepchk(
    oldstep: float,
    cvec: NDArray[np.float64],
    deltac: NDArray[np.float64],
    limwrd: list[bool],
    ind: int,
    climit: NDArray[np.float64],
    active: NDArray[np.bool_] | NDArray[np.intp],  # a mask (monotone smoothing) or indices (registration)
) -> tuple[float, int, list[bool]]:
    """R's ``stepchk``: shorten the step so that no coefficient leaves ``climit``."""
    n = deltac.size
    bot, top = climit[:n], climit[n:]
    newstep = oldstep
    limwrd = list(limwrd)
    stepi = oldstep * deltac
    # R: index <- stepi[active] == stepmin, a logical as long as the active set, which R
    # recycles over all coefficients when it indexes; np.resize recycles the same way
    index = np.resize(stepi[active] == stepi.min(), n)
    if np.any(stepi[index] < bot[index] - cvec[index]) and np.any(deltac[index] != 0):
        newstep = float(np.min((bot[index] - cvec[index]) / deltac[index]))
        if limwrd[1]:
            ind = 1
        else:
            limwrd[1] = True
    else:
        limwrd[1] = False
    index = np.resize(stepi[active] == stepi.max(), n)
    if np.any(stepi[index] > top[index] - cvec[index]) and np.any(deltac[index] != 0):
        newstep = float(np.min((top[index] - cvec[index]) / deltac[index]))
        if limwrd[0]:
            ind = 1
        else:
            limwrd[0] = True
    else:
        limwrd[0] = False
    return newstep, ind, limwrd


def _cubic_step(a: float, fa: float, ga: float, b: float, fb: float, gb: float, cap: bool) -> float:
    """The cubic-interpolation step of R's ``stepit`` between points a and b (slopes ga, gb)."""
    z = (3.0 / (b - a)) * (fa - fb) + ga + gb
    w = z * z - ga * gb
    if abs(ga + gb + 2 * z) >= 1e-5 and w > 0:
        w = np.sqrt(w)
        return float(a + (1 - ((gb + w - z) / (gb - ga + 2 * w))) * (b - a))
    step = a - ga * ((b - a) / (gb - ga))
    if cap:
        aerror = max(a, b)  # R: the larger of the two step lengths
        if step > 2 * aerror:
            step = 2 * aerror
    return float(step)


def stepit(lm: NDArray[np.float64], ips: int, dblwrd: list[bool], maxstep: float) -> tuple[int, int, list[bool]]:
    """R's ``stepit`` on ``lm`` (R's ``linemat``: rows step, slope, value; updated in place).

    Returns (ips, ind, dblwrd). Columns (0-based): 0 the start, 1-3 earlier
    points, 4 the current trial.
    """
    test1 = lm[2, 4] <= lm[2, 0] + lm[0, 4] * lm[1, 0] / 20 and abs(lm[1, 4]) <= abs(lm[1, 0]) / 10
    test2 = lm[2, 4] > lm[2, 0]
    test3 = lm[1, 4] > 0
    if (test1 or not test3) and test2:  # the step is halved
        if dblwrd[1]:
            return 0, 5, dblwrd
        lm[0, 4] = min(lm[0, 4] / 2, maxstep)
        lm[:, 1] = lm[:, 0]
        lm[:, 2] = lm[:, 0]
        return 0, 2, [True, dblwrd[1]]
    if test1:
        return ips, 0, dblwrd
    if test3:
        lm[:, 3] = lm[:, 4]
        # R: between column 3 (a) and the trial (b), the 2*aerror cap with aerror = max(a, b)
        a, b = lm[0, 2], lm[0, 4]
        lm[0, 4] = min(_cubic_step(a, lm[2, 2], lm[1, 2], b, lm[2, 4], lm[1, 4], cap=True), maxstep)
        return 1, 2, [False, False]
    lm[:, 1] = lm[:, 2]
    lm[:, 2] = lm[:, 4]
    if ips == 1:
        a, b = lm[0, 4], lm[0, 3]
        lm[0, 4] = min(_cubic_step(a, lm[2, 4], lm[1, 4], b, lm[2, 3], lm[1, 3], cap=True), maxstep)
        return ips, 2, [False, False]
    if (lm[1, 2] - lm[1, 1]) * (lm[0, 2] - lm[0, 1]) > 0:
        a, b = lm[0, 1], lm[0, 2]
        lm[0, 4] = min(_cubic_step(a, lm[2, 1], lm[1, 1], b, lm[2, 2], lm[1, 2], cap=False), maxstep)
        return ips, 2, [False, False]
    if dblwrd[0]:
        return ips, 5, dblwrd
    lm[0, 4] = min(2 * lm[0, 4], maxstep)
    return ips, 2, [dblwrd[0], True]
