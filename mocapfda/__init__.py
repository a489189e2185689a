"""mocapfda: functional data analysis of motion-capture curves.

The data flow shows in the module names::

    frames  -> angles -> cycles -> rfda (smooth_basis, pca_fd) -> filter -> metrics
    markers    joint      time-       R-compatible curves            f-PCA     variation,
               angles     normalised  and f-PCA                      filter    variance

``simulate`` holds the synthetic robot-arm and gait experiments (with their
ground truth) and ``experiments`` runs them end to end.

Public names are loaded lazily so that ``mocapfda --help`` stays fast and a
missing optional piece fails only when it is used.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# public name -> module that defines it
_EXPORTS: dict[str, str] = {
    # files -> recordings -> session curves
    "Recording": "mocapfda.io",
    "read_c3d": "mocapfda.io",
    "read_trc": "mocapfda.io",
    "read_csv": "mocapfda.io",
    "fill_gaps": "mocapfda.io",
    "to_lab_axes": "mocapfda.io",
    "read_model": "mocapfda.model",
    "load_model": "mocapfda.model",
    "process_file": "mocapfda.sessions",
    "session_curves": "mocapfda.sessions",
    "read_curves": "mocapfda.sessions",
    "curves_to_fdatagrid": "mocapfda.sessions",
    # markers -> segment frames -> joint angles
    "segment_frames": "mocapfda.frames",
    "SegmentFrames": "mocapfda.frames",
    "relative_rotation": "mocapfda.angles",
    "rotation_to_angles": "mocapfda.angles",
    "angles_to_rotation": "mocapfda.angles",
    "joint_angles": "mocapfda.angles",
    "SEQUENCES": "mocapfda.angles",
    "PAPER_SEQUENCE": "mocapfda.angles",
    "CLINICAL_SEQUENCES": "mocapfda.angles",
    # cycles and gait events
    "find_cycle_events": "mocapfda.cycles",
    "time_normalise": "mocapfda.cycles",
    "dtw_normalise": "mocapfda.cycles",
    "mean_cycle": "mocapfda.cycles",
    "ImplausibleEventsError": "mocapfda.cycles",
    "heel_contacts": "mocapfda.gait_events",
    # R-compatible functional data core
    "fdpar": "mocapfda.rfda",
    "FdPar": "mocapfda.rfda",
    "smooth_basis": "mocapfda.rfda",
    "SmoothBasisResult": "mocapfda.rfda",
    "lambda2gcv": "mocapfda.rfda",
    "optimise_lambda": "mocapfda.rfda",
    "pca_fd": "mocapfda.rfda",
    "PcaFd": "mocapfda.rfda",
    "varmx_pca_fd": "mocapfda.rfda",
    "eval_fd": "mocapfda.rfda",
    "inprod": "mocapfda.rfda",
    "eval_penalty": "mocapfda.rfda",
    "mean_fd": "mocapfda.rfda",
    "center_fd": "mocapfda.rfda",
    "std_fd": "mocapfda.rfda",
    "harmonic_acceleration": "mocapfda.rfda",
    "LambdaChoice": "mocapfda.rfda",
    "create_fourier_basis": "mocapfda.rfda",
    "create_bspline_basis": "mocapfda.rfda",
    "basis_matrix": "mocapfda.rfda",
    "coefs_to_r": "mocapfda.rfda",
    "fd_from_r": "mocapfda.rfda",
    # more of R fda (issue 12): derivatives, Data2fd, operators, bases, bivariate fd
    "deriv_fd": "mocapfda.rfda",
    "predict_fd": "mocapfda.rfda",
    "data2fd": "mocapfda.rfda",
    "smooth_basis_par": "mocapfda.rfda",
    "lfd": "mocapfda.rfda",
    "int2lfd": "mocapfda.rfda",
    "vec2lfd": "mocapfda.rfda",
    "create_constant_basis": "mocapfda.rfda",
    "create_monomial_basis": "mocapfda.rfda",
    "var_fd": "mocapfda.rfda",
    "cor_fd": "mocapfda.rfda",
    "eval_bifd": "mocapfda.rfda",
    "Bifd": "mocapfda.rfda",
    # filter and metrics
    "FPCAFilter": "mocapfda.filter",
    "variation_from_reference": "mocapfda.metrics",
    "between_session_variance": "mocapfda.metrics",
    "rmse": "mocapfda.metrics",
}

__all__ = sorted(_EXPORTS) + ["__version__"]


def __getattr__(name: str) -> Any:
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'mocapfda' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # cache: later look-ups skip __getattr__
    return value


def __dir__() -> list[str]:
    return __all__
