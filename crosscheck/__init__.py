"""Cross-checks of mocapfda against R's fda package, through rpy2.

Run from the repository root (the package is not installed by pip)::

    python -m crosscheck parity --mode auto --out results/crosscheck
    python -m crosscheck record --out crosscheck/fixtures
    python -m crosscheck bench ...

Modules, in the order the data flows:

``rbridge``
    loads R (and fda) once, serialises every R call behind one lock, converts
    numpy arrays with a *local* rpy2 converter, and turns R warnings and errors
    into Python warnings and exceptions carrying R's own message.
``cases``
    the fixed cases: seeded inputs made with mocapfda's simulations, and the
    basis / lambda / centring / number-of-variables settings of each case.
``rside`` / ``pyside``
    the same computation done by R fda and by mocapfda, returning the same
    named quantities in R's array layout.
``compare``
    relative differences, the tolerance of each quantity in each ``inprod``
    mode, and the reason for every difference.
``fixtures``
    R's outputs recorded by ``record`` and compared by ``parity --mode fixtures``
    when R or fda is not available.
``parity`` / ``record`` / ``report``
    the subcommands and their json / markdown / figure output.
"""
