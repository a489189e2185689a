"""Seeds: the one rule every random function in mocapfda (and crosscheck) follows.

A ``seed`` is an int >= 0, a ``numpy.random.SeedSequence`` or a ``numpy.random.Generator``.
``None`` is refused everywhere: mocapfda never draws OS entropy behind the caller's back, so
the same call gives the same numbers (pass ``seed=0``, or a fresh ``SeedSequence()`` when
you do want entropy, and keep its ``entropy`` to reproduce the run).

- :func:`as_generator` makes the Generator a function draws from. An int or SeedSequence
  gives a fresh Generator; a Generator is used as it is (its state advances: the caller owns
  the stream).
- :func:`root_seed` and :func:`child` key the streams of a multi-part run (subject ``i``'s
  trials, radius ``r``'s sessions) by *what* they are rather than by draw order, so one part's
  numbers do not depend on how many other parts the run has. A Generator contributes one draw
  to the root.
"""

from __future__ import annotations

import numbers

import numpy as np

__all__ = ["Seed", "as_generator", "child", "root_seed"]

#: What every random function in mocapfda accepts as ``seed``.
Seed = int | np.random.Generator | np.random.SeedSequence


def _check(seed: object) -> None:
    if isinstance(seed, (np.random.Generator, np.random.SeedSequence)):
        return
    if seed is None or isinstance(seed, (bool, np.bool_)) or not isinstance(seed, numbers.Integral):
        raise TypeError(
            "seed must be an int >= 0, a numpy.random.SeedSequence or a numpy.random.Generator, "
            f"got {seed!r}; pass e.g. seed=0 for reproducible numbers (mocapfda never draws OS entropy itself)"
        )
    if seed < 0:
        raise ValueError(f"seed must be a non-negative int, got {seed}")


def as_generator(seed: Seed) -> np.random.Generator:
    """The ``numpy.random.Generator`` a ``seed`` argument stands for.

    Parameters
    ----------
    seed : int, numpy.random.SeedSequence or numpy.random.Generator
        An int or a SeedSequence gives a fresh generator (same seed, same numbers); a
        Generator is returned as it is.

    Returns
    -------
    numpy.random.Generator

    Examples
    --------
    >>> a = as_generator(3).normal(size=2)
    >>> b = as_generator(3).normal(size=2)
    >>> bool((a == b).all())
    True
    """
    _check(seed)
    if isinstance(seed, np.random.Generator):
        return seed
    return np.random.default_rng(seed if isinstance(seed, np.random.SeedSequence) else int(seed))


def root_seed(seed: Seed) -> np.random.SeedSequence:
    """The root ``SeedSequence`` of a multi-part run (a Generator contributes one draw).

    Examples
    --------
    >>> root_seed(5).entropy
    5
    """
    _check(seed)
    if isinstance(seed, np.random.SeedSequence):
        return seed
    if isinstance(seed, np.random.Generator):
        return np.random.SeedSequence(int(seed.integers(2**63)))
    return np.random.SeedSequence(int(seed))


def child(root: np.random.SeedSequence, *key: int) -> np.random.SeedSequence:
    """The stream keyed ``key`` under ``root``.

    Keyed like ``SeedSequence.spawn``, but the key is the caller's (a subject's index, a
    radius in 1e-4 cm) rather than a spawn counter, so a child depends on ``(root, key)``
    only.

    Examples
    --------
    >>> r = root_seed(0)
    >>> bool((as_generator(child(r, 1, 2)).random(3) == as_generator(child(r, 1, 2)).random(3)).all())
    True
    """
    return np.random.SeedSequence(root.entropy, spawn_key=tuple(root.spawn_key) + tuple(int(k) for k in key))
