"""mocapfda: functional data analysis of motion-capture curves.

The data flow shows in the module names, one layer each::

    io -> model -> frames -> angles -> cycles / gait_events -> sessions -> pipeline (filter) -> metrics
    files  marker   segment   joint    events, time-          session     f-PCA or placement   variation,
           model    frames    angles   normalised cycles      curves      filter per group     inference

``rfda`` is the R-fda-compatible functional data core the filter runs on; ``simulate`` makes the
synthetic markers and their ground truth; ``experiments`` and ``cli`` only orchestrate and report.

**The namespace rule.** The top level holds the pipeline, one name per step a lab runs, and the
filters; every R fda function lives in :mod:`mocapfda.rfda` under R's name in snake case
(``rfda.smooth_basis``, ``rfda.pca_fd``) and none of them at the top level, so one import tells
a statistician which conventions a name follows (R's array layout and argument meaning in
``rfda``; scikit-fda's objects and scikit-learn's names everywhere else). Subpackages
(``mocapfda.rfda``, ``mocapfda.io``, ``mocapfda.simulate``, ...) are attributes too.

Public names are loaded lazily so that ``mocapfda --help`` stays fast and a missing optional
piece fails only when it is used.
"""

from __future__ import annotations

import importlib
import importlib.util
from typing import Any

__version__ = "0.1.0"

# public name -> module that defines it, by layer
_EXPORTS: dict[str, str] = {
    # files -> recordings
    "Recording": "mocapfda.io",
    "read_c3d": "mocapfda.io",
    "read_trc": "mocapfda.io",
    "read_csv": "mocapfda.io",
    "fill_gaps": "mocapfda.io",
    "to_lab_axes": "mocapfda.io",
    # the marker model
    "MarkerModel": "mocapfda.model",
    "read_model": "mocapfda.model",
    "load_model": "mocapfda.model",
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
    # events and cycles
    "find_cycle_events": "mocapfda.cycles",
    "time_normalise": "mocapfda.cycles",
    "dtw_normalise": "mocapfda.cycles",
    "mean_cycle": "mocapfda.cycles",
    "ImplausibleEventsError": "mocapfda.cycles",
    "heel_contacts": "mocapfda.gait_events",
    # recordings -> session curves (the tidy curves table)
    "process_recording": "mocapfda.sessions",
    "process_file": "mocapfda.sessions",
    "session_curves": "mocapfda.sessions",
    "read_curves": "mocapfda.sessions",
    "write_curves": "mocapfda.sessions",
    "curves_to_fdatagrid": "mocapfda.sessions",
    # the filters, and the pipeline that runs them per group and per variable
    "FPCAFilter": "mocapfda.filter",
    "PlacementFilter": "mocapfda.placement",
    "PlacementSpaceFilter": "mocapfda.placement",
    "loso_n_components": "mocapfda.filter",
    "filter_sessions": "mocapfda.pipeline",
    "filter_table": "mocapfda.pipeline",
    # metrics and inference
    "variation_from_reference": "mocapfda.metrics",
    "between_session_variance": "mocapfda.metrics",
    "rmse": "mocapfda.metrics",
    "filter_score": "mocapfda.metrics",
    "session_effect_test": "mocapfda.inference",
}

__all__ = [*_EXPORTS, "__version__"]


def __getattr__(name: str) -> Any:
    if not name.startswith("_") and importlib.util.find_spec(f"mocapfda.{name}") is not None:
        # every subpackage and module is an attribute (``mocapfda.rfda.pca_fd``); `from mocapfda import
        # joint_centres` asks here first, so it must not build the hint below (which imports rfda, and
        # with it scikit-fda, in every new worker process)
        return importlib.import_module(f"mocapfda.{name}")
    try:
        module = _EXPORTS[name]
    except KeyError:
        hint = ""
        if not name.startswith("_"):
            rfda = importlib.import_module("mocapfda.rfda")
            if name in getattr(rfda, "__all__", ()):
                hint = f"; R fda's functions live in mocapfda.rfda: use mocapfda.rfda.{name}"
        raise AttributeError(f"module 'mocapfda' has no attribute {name!r}{hint}") from None
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # cache: later look-ups skip __getattr__
    return value


def __dir__() -> list[str]:
    return __all__
