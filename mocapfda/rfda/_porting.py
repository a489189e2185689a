"""Every function R fda 6.3.0 exports, and what mocapfda has for it (the porting table).

:data:`PORTING` maps each name of fda's ``NAMESPACE`` ``export(...)`` list to
``(python_name, note)``:

* ``python_name`` set and defined in :mod:`mocapfda.rfda`: **ported**; a note
  says how it differs from R (empty: same arguments and results);
* ``python_name`` set but not (yet) defined: **planned** under that name;
* ``python_name`` ``None``: **not ported**, and the note says why.

``docs/porting.md`` is generated from this table (``python docs/porting_table.py``)
and ``tests/test_rfda_porting.py`` checks that the table lists every export of
fda's NAMESPACE and that the page is up to date, so neither can go stale.
:func:`missing_attribute` is the message of the ``AttributeError`` that
``mocapfda.rfda`` raises for an R function it lacks.
"""

from __future__ import annotations

import keyword

__all__ = ["PORTING", "PORTING_DOC", "lookup", "missing_attribute", "resolve", "snake", "status"]

PORTING_DOC = "docs/porting.md"

_INTERNAL = "an internal helper of fda's own code (argument checks, debugging); Python checks its arguments itself"
_S3 = "an S3 method R dispatches to; call the generic's port"
_CSTR = "the CSTR chemical-reactor example of Ramsay et al. (2007) parameter cascading; outside motion capture"
_PACE = "sparse-data PACE (Yao, Mueller and Wang 2005); not needed for densely sampled motion-capture curves"
_OPS = (
    "fd arithmetic: scikit-fda's FDataBasis adds, subtracts and indexes curves on one basis; R's "
    "product-basis arithmetic is private to fregress (rfda._fdarith)"
)
_BASIS_KIND = "basis type not ported: mocapfda's curves use B-spline, Fourier, constant and monomial bases"
_SPARSE = "sparse (irregular, few points per curve) smoothing; motion-capture curves are dense"

# R name -> (Python name in mocapfda.rfda or None, note)
PORTING: dict[str, tuple[str | None, str]] = {
    "AmpPhaseDecomp": (None, "amplitude/phase decomposition after registration; not needed by the paper yet"),
    "as.array3": (None, "R array helper; numpy reshapes (coefs_to_r gives R's 3-D layout)"),
    "as.fd": (None, "conversion of R objects (fdSmooth, smooth.spline, function); results here are FDataBasis"),
    "as.POSIXct1970": (None, "date helper for R's time classes; not about functional data"),
    "axisIntervals": (
        None,
        "axis labelling helper for R graphics; matplotlib sets ticks"
        " (crosscheck/demos/canadian_weather_smoothing.py draws its month and quarter intervals)",
    ),
    "axesIntervals": (None, "axis labelling helper for R graphics; matplotlib sets ticks"),
    "basisfd": (None, "R's basis constructor; the bases are scikit-fda Basis objects (create_*_basis)"),
    "bifd": ("Bifd", "a dataclass of coefficients and the two bases"),
    "bifdPar": ("bifdpar", "returns a BifdPar dataclass"),
    "boxplot.fd": (None, "functional boxplots: scikit-fda's skfda.exploratory.visualization.Boxplot"),
    "boxplot.fdPar": (None, "functional boxplots: scikit-fda's skfda.exploratory.visualization.Boxplot"),
    "boxplot.fdSmooth": (None, "functional boxplots: scikit-fda's skfda.exploratory.visualization.Boxplot"),
    "bsplinepen": (None, "B-spline penalty matrix: eval_penalty(basis, lfd) computes it for every basis"),
    "bsplineS": (None, "B-spline values at points: basis_matrix(create_bspline_basis(...), x, deriv)"),
    "cca.fd": ("cca_fd", "returns a CcaFd dataclass (R's list fields as attributes)"),
    "center.fd": ("center_fd", ""),
    "checkDim3": (None, _INTERNAL),
    "checkDims3": (None, _INTERNAL),
    "checkLogical": (None, _INTERNAL),
    "checkNumeric": (None, _INTERNAL),
    "checkLogicalInteger": (None, _INTERNAL),
    "cor.fd": ("cor_fd", ""),
    "covPACE": (None, _PACE),
    "CRAN": (None, "R helper that tells whether R runs on CRAN's check machines"),
    "create.bspline.basis": ("create_bspline_basis", "returns a scikit-fda BSplineBasis"),
    "create.constant.basis": ("create_constant_basis", "returns a scikit-fda ConstantBasis"),
    "create.exponential.basis": (None, _BASIS_KIND),
    "create.fourier.basis": ("create_fourier_basis", "returns a scikit-fda FourierBasis"),
    "create.monomial.basis": ("create_monomial_basis", "returns a scikit-fda MonomialBasis"),
    "create.polygonal.basis": (None, _BASIS_KIND),
    "create.power.basis": (None, _BASIS_KIND),
    "CSTR2in": (None, _CSTR),
    "CSTR2": (None, _CSTR),
    "CSTRfitLS": (None, _CSTR),
    "CSTRfn": (None, _CSTR),
    "CSTRres": (None, _CSTR),
    "CSTRsse": (None, _CSTR),
    "cumfd": (None, "cumulative distribution of a sample as a function; not used in gait analysis"),
    "cycleplot.fd": (None, "phase plot of periodic curves; plot_fd draws the curves"),
    "Data2fd": ("data2fd", ""),
    "deriv.fd": ("deriv_fd", ""),
    "df2lambda": ("df2lambda", ""),
    "dirs": (None, "R file-system helper (lists folders); not about functional data"),
    "Eigen": (None, "R's eigen with sorted output: numpy.linalg.eigh"),
    "eigen.pda": (None, "stability analysis of a pda.fd fit; not ported with pda_fd yet"),
    "eval.basis": (
        "eval_basis",
        "R's argument names (evalarg, basisobj, Lfdobj); basis_matrix is the Python-style twin",
    ),
    "eval.bifd": ("eval_bifd", ""),
    "eval.fd": ("eval_fd", ""),
    "eval.monfd": ("eval_monfd", ""),
    "eval.penalty": ("eval_penalty", ""),
    "eval.posfd": ("eval_posfd", ""),
    "evaldiag.bifd": (None, "diagonal of a bivariate fd: np.diag(eval_bifd(t, t, b))"),
    "expon": (None, _BASIS_KIND),
    "exponentiate.fd": (None, "powers of an fd by refitting; evaluate, power and smooth_basis instead"),
    "exponpen": (None, _BASIS_KIND),
    "fd": (
        "fd",
        "fd(coef, basisobj, fdnames) in R's order; fdnames go to scikit-fda's argument, sample and coordinate names",
    ),
    "fbplot": (None, "functional boxplots: scikit-fda's skfda.exploratory.visualization.Boxplot"),
    "fd2list": ("fd2list", ""),
    "fdlabels": (None, "R plotting helper that reads fdnames; matplotlib labels are set on the Axes"),
    "fdPar": ("fdpar", "returns an FdPar dataclass"),
    "fdParcheck": (None, _INTERNAL),
    "fourier": (None, "Fourier values at points: basis_matrix(create_fourier_basis(...), x, deriv)"),
    "fourierpen": (None, "Fourier penalty matrix: eval_penalty(basis, lfd)"),
    "Fperm.fd": ("fperm_fd", "seeded (seed=) or a fixed set of permutations; returns an FPermFd dataclass"),
    "fRegress": (
        "fregress",
        "returns an FRegress dataclass; every coefficient is estimated (R's fdPar(estimate=FALSE) in betalist is not taken)",
    ),
    "fRegress.fd": (None, _S3 + " (fregress)"),
    "fRegress.CV": ("fregress_cv", "returns an FRegressCV dataclass"),
    "fRegress.stderr": ("fregress_stderr", "returns the FRegress with its standard errors"),
    "fRegress.double": (None, _S3 + " (fregress)"),
    "fRegress.formula": (None, "R's formula interface; Python passes the response and covariate lists"),
    "Fstat.fd": ("fstat_fd", "returns (F, argvals)"),
    "geigen": (None, "generalised symmetric eigenproblem: scipy.linalg.eigh(a, b)"),
    "getbasismatrix": ("basis_matrix", "basis_matrix(basis, x, deriv): one row per point as R"),
    "getbasispenalty": ("eval_penalty", "eval_penalty(basis, lfd) for every basis"),
    "getbasisrange": (None, "basis.domain_range[0] in scikit-fda"),
    "inprod": ("inprod", ""),
    "inprod.bspline": (None, "inprod computes B-spline products exactly (inprod='exact')"),
    "int2Lfd": ("int2lfd", "returns a scikit-fda LinearDifferentialOperator"),
    "intensity.fd": (None, "intensity of a point process; not used in gait analysis"),
    "is.basis": (None, "isinstance(x, skfda.representation.basis.Basis)"),
    "is.fd": (None, "isinstance(x, skfda.representation.basis.FDataBasis)"),
    "is.fdPar": (None, "isinstance(x, mocapfda.rfda.FdPar)"),
    "is.fdSmooth": (None, "isinstance(x, mocapfda.rfda.SmoothBasisResult)"),
    "is.Lfd": (None, "isinstance(x, skfda.misc.operators.LinearDifferentialOperator)"),
    "lambda2df": ("lambda2df", ""),
    "lambda2gcv": ("lambda2gcv", "the GCV criterion of smooth_basis; argument log10lambda as R"),
    "landmarkreg": ("landmarkreg", "returns a LandmarkReg dataclass"),
    "Lfd": ("lfd", "lfd(nderiv, bwtlist): a scikit-fda LinearDifferentialOperator"),
    "lines.fdSmooth": (None, "R graphics; plot_fd(result.fd, axes=ax) draws on existing axes"),
    "linmod": ("linmod", "returns a Linmod dataclass"),
    "lnsrch": (None, "R's line search inside smooth.monotone; private to smooth_monotone here"),
    "matplot": (None, "R graphics; matplotlib's Axes.plot draws columns"),
    "matplot.default": (None, "R graphics; matplotlib's Axes.plot draws columns"),
    "mean.fd": ("mean_fd", ""),
    "minus.fd": (None, _OPS),
    "monfn": (None, "the monotone function h = integral exp W: eval_monfd(x, wfd)"),
    "mongrad": (None, "gradient of monfn, private to the registration and monotone smoothing code"),
    "monhess": (None, "Hessian of monfn, private to the registration code"),
    "monomial": (None, "monomial values at points: basis_matrix(create_monomial_basis(...), x)"),
    "monomialpen": (None, "monomial penalty matrix: eval_penalty(basis, lfd)"),
    "norder": (None, "order of a B-spline basis: basis.order in scikit-fda"),
    "norder.bspline": (None, "order of a B-spline basis: basis.order in scikit-fda"),
    "objAndNames": (None, _INTERNAL),
    "odesolv": (
        "odesolv",
        "R's steps and values; too many steps is a ValueError (R: a warning and no result), no progress dots",
    ),
    "pca.fd": ("pca_fd", "returns a PcaFd dataclass"),
    "pcaPACE": (None, _PACE),
    "pda.fd": (
        "pda_fd",
        "weights come back as FDataBasis; a fixed weight is fixed_weight(fd) (R: fdPar(estimate=FALSE)); fixed"
        " weights, unequal orders, order 0 and several variables with forcing functions solve the documented"
        " least-squares problem where R's code stops or errs",
    ),
    "pda.overlay": (None, "plot of pda.fd's discriminant over time; not ported with pda_fd yet"),
    "phaseplanePlot": (None, "phase-plane plot (velocity against acceleration); plot_fd of deriv_fd pairs"),
    "polintmat": (None, "Neville extrapolation, private to the monotone-function code"),
    "plot.cca.fd": ("plot_cca_fd", "matplotlib; draws on a Figure passed in or a new one"),
    "plot.fd": ("plot_fd", "matplotlib; draws on Axes passed in or a new Figure"),
    "plot.pca.fd": ("plot_pca_fd", "matplotlib; returns the Figure"),
    "plotbeta": (None, "plot of fRegress coefficients with bands; plotted with fregress's results"),
    "plotfit.fd": ("plotfit_fd", "matplotlib; returns the Figure"),
    "plotfit.fdSmooth": (None, _S3 + " (plotfit_fd with result.fd)"),
    "plotscores": ("plotscores", "matplotlib; draws on Axes passed in or a new Figure"),
    "plus.fd": (None, _OPS),
    "polyg": (None, _BASIS_KIND),
    "polygpen": (None, _BASIS_KIND),
    "powerbasis": (None, _BASIS_KIND),
    "powerpen": (None, _BASIS_KIND),
    "ppBspline": (None, "piecewise-polynomial form of B-splines; scipy.interpolate.PPoly.from_spline"),
    "predict.basisfd": (None, _S3 + " (basis_matrix)"),
    "predict.fd": ("predict_fd", ""),
    "predict.fdPar": (None, _S3 + " (predict_fd)"),
    "predict.fRegress": (None, _S3 + " (fregress's result)"),
    "predict.fdSmooth": (None, _S3 + " (predict_fd with result.fd)"),
    "project.basis": ("project_basis", ""),
    "quadset": (None, "quadrature points of a basis, private to the integrals (inprod='r' reproduces R's)"),
    "reconsCurves": (None, _PACE),
    "register.fd": ("register_fd", "returns a RegisterFd dataclass"),
    "register.newfd": (None, "applies a registration's warping to new curves; not ported yet"),
    "scoresPACE": (None, _PACE),
    "sd.fd": ("sd_fd", "the same function as std_fd (R's alias)"),
    "std.fd": ("std_fd", ""),
    "stdev.fd": ("sd_fd", "R's alias of std.fd"),
    "stddev.fd": ("sd_fd", "R's alias of std.fd"),
    "smooth.basis": (
        "smooth_basis",
        "returns a SmoothBasisResult dataclass; above cond 1e4 refined to the minimiser of the criterion with"
        " the B-spline penalty as the exact integral (R solves its float matrix: 5e-4 off at handwrit.R's"
        " cond 2.5e12)",
    ),
    "smooth.basis1": (None, "R's internal case of smooth.basis (one-dimensional y); smooth_basis"),
    "smooth.basis2": (None, "R's internal case of smooth.basis (matrix y); smooth_basis"),
    "smooth.basis3": (None, "R's internal case of smooth.basis (3-D y); smooth_basis"),
    "smooth.bibasis": (None, "smoothing of surfaces over a tensor basis; motion-capture curves have one argument"),
    "smooth.fd": (None, "smooth_fdpar(fdobj, lfd, lambda_) does the same from the curve's own basis"),
    "smooth.basisPar": ("smooth_basis_par", ""),
    "smooth.fdPar": ("smooth_fdpar", ""),
    "smooth.monotone": ("smooth_monotone", "returns a SmoothMonotone dataclass; Flist always a list"),
    "smooth.morph": ("smooth_morph", ""),
    "smooth.pos": ("smooth_pos", "returns a SmoothPos dataclass"),
    "smooth.basis.sparse": (None, _SPARSE),
    "smooth.sparse.mean": (None, _SPARSE),
    "sparse.list": (None, _SPARSE),
    "sparse.mat": (None, _SPARSE),
    "stepchk": (None, "step-size check inside R's optimisers; private to smooth_monotone here"),
    "stepit": (None, "step-size update inside R's optimisers; private to smooth_monotone here"),
    "symsolve": (None, "symmetric solve: scipy.linalg.solve(a, b, assume_a='sym')"),
    "[.fd": (None, _OPS),
    "times.fd": (None, _OPS),
    "tperm.fd": ("tperm_fd", "seeded (seed=) or a fixed set of permutations; returns a TPermFd dataclass"),
    "trapzmat": (None, "trapezoid inner products of sampled functions; numpy/scipy.integrate.trapezoid"),
    "var.fd": ("var_fd", ""),
    "varmx": (None, "varimax rotation of a loading matrix; used by varmx_pca_fd and varmx_cca_fd"),
    "varmx.cca.fd": ("varmx_cca_fd", ""),
    "varmx.pca.fd": ("varmx_pca_fd", ""),
    "vec2Lfd": ("vec2lfd", ""),
    "wtcheck": (None, _INTERNAL),
    "ycheck": (None, _INTERNAL),
    "zerobasis": (None, "the orthonormal zero-sum basis, private to the registration code"),
    "zerofind": (None, _INTERNAL),
}


def snake(r_name: str) -> str:
    """The snake-case Python spelling of an R name (``smooth.basis`` -> ``smooth_basis``, ``fRegress`` -> ``fregress``).

    Examples
    --------
    >>> snake("Fperm.fd"), snake("[.fd")
    ('fperm_fd', '__fd')
    """
    out = "".join(c if c.isalnum() else "_" for c in r_name).lower()
    return out + "_" if keyword.iskeyword(out) else out


def lookup(name: str) -> str | None:
    """The R name an attribute name means: R's own spelling, or its snake case; ``None`` if neither."""
    if name in PORTING:
        return name
    for r_name, (py, _) in PORTING.items():
        if snake(r_name) == name or py == name:
            return r_name
    return None


def status(r_name: str, defined: set[str]) -> tuple[str, str]:
    """(status, detail) of one R export; ``defined`` holds the names :mod:`mocapfda.rfda` defines."""
    py, note = PORTING[r_name]
    if py is None:
        return "not ported", note
    if py not in defined:
        return "planned", f"`{py}` (not in this version yet){'; ' + note if note else ''}"
    if note:
        return "ported with differences", note
    return "ported", ""


def missing_attribute(name: str, defined: set[str]) -> str:
    """The message of the AttributeError for an attribute ``mocapfda.rfda`` lacks.

    ``defined`` holds the names the module defines.

    Examples
    --------
    >>> print(missing_attribute("register.newfd", set()))  # doctest: +NORMALIZE_WHITESPACE
    module 'mocapfda.rfda' has no attribute 'register.newfd': R fda's register.newfd is not ported (applies a
    registration's warping to new curves; not ported yet); see the porting table, docs/porting.md
    >>> print(missing_attribute("fdPar", {"fdpar"}))
    module 'mocapfda.rfda' has no attribute 'fdPar': R fda's fdPar is mocapfda.rfda.fdpar; see the porting table, docs/porting.md
    """
    head = f"module 'mocapfda.rfda' has no attribute {name!r}"
    r_name = lookup(name)
    if r_name is None:
        return head
    py, note = PORTING[r_name]
    if py is None:
        return f"{head}: R fda's {r_name} is not ported ({note}); see the porting table, {PORTING_DOC}"
    if py in defined:
        return f"{head}: R fda's {r_name} is mocapfda.rfda.{py}; see the porting table, {PORTING_DOC}"
    return f"{head}: R fda's {r_name} is not ported yet (planned as {py}); see the porting table, {PORTING_DOC}"


def resolve(name: str, defined: set[str]) -> str | None:
    """The defined Python name an R name that is not a Python identifier stands for (``"smooth.basis"``).

    Such names can only be reached with ``getattr``, so they cannot shadow
    anything; R names that are identifiers (``fdPar``) are not resolved: one
    Python name per function, the error points to it.
    """
    if name.isidentifier():
        return None
    entry = PORTING.get(name)
    if entry is None or entry[0] is None or entry[0] not in defined:
        return None
    return entry[0]
