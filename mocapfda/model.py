"""The marker-model file: which markers make which segment, which joints, how to cut cycles.

A model is a small TOML file (read with :mod:`tomllib`, ``tomli`` on Python
3.10).  It is data: nothing in it is executed, and it is checked completely
before any computing.  The schema::

    [model]
    name = "right knee"
    [lab]                       # optional: the file's axes -> X progression, Z up
    up = "z"                    # x|y|z|-x|-y|-z
    forward = "auto"            # an axis as above, or "auto": the walking direction from the limbs'
                                # swing (treadmills included; mocapfda.sessions.prepare_recording)
    [virtual]                   # optional: points made from markers
    PELVIS = { mean = ["LASI", "RASI", "LPSI", "RPSI"] }
    KNEE_FRONT = { marker = "RKJC", offset = [0.1, 0, 0] }   # lab metres, after [lab]
    [segments.thigh_r]          # the arguments of segment_frames, by marker name
    z_start = "RKJC"
    z_end = "RHJC"
    plane = "RKneeMed"
    plane_axis = "y"            # optional, as segment_frames
    origin = "z_start"          # optional, as segment_frames
    [joints.knee_r]
    parent = "thigh_r"          # a segment, or "lab" for the laboratory frame
    child = "shank_r"
    sequence = "yxz"            # any of the 12 sequences
    names = ["flexion", "adduction", "rotation"]
    signs = [1, -1, -1]         # optional, one per angle
    [cycles]
    method = "events"           # "events" (from the file), "heel_contacts", or "extremum"
    side = "right"              # events / heel_contacts
    heel = "RHEE"               # heel_contacts
    pelvis = "PELVIS"           # heel_contacts
    detector = "zeni"           # heel_contacts: "zeni" (default) or "highpass" (Desailly 2009)
    # extremum: marker = "M1", axis = "z", kind = "max"
    n_points = 101
    normalisation = "linear"    # or "dtw"

Optional keys beyond the issue's schema: ``[model] description``,
``[lab] min_travel_m``, ``[gaps] max_gap_s`` (spline gap filling before
anything else; default 0.1 s, 0 to switch it off), ``[segments.*]
calibration = "static"`` (the segment's anatomical frame is the lab frame in
a static standing trial: see :func:`mocapfda.sessions.static_calibration`),
``[joints.*] unwrap`` (default true), ``[cycles] label`` (the event label,
default ``"Foot Strike"``) and ``direction`` (heel_contacts' progression
axis, default from the pelvis' travel).

Plug-in-Gait-class keys (the shipped ``plug_in_gait_lower`` model uses most of them; its conventions
are in ``docs/plug_in_gait.md``)::

    [lab]
    up = "z"
    forward = "facing"          # the horizontal file axis closest to (left - right) x up:
    facing = { left = "LASI", right = "RASI" }   # a treadmill's progression, from the pelvis
    [subject]                   # measurements in mm; the C3D's PROCESSING group wins over these
    marker_diameter_mm = 14     # (LLegLength, RKneeWidth, ...: MEASUREMENTS), the command line's
    right_leg_length_mm = 900   # --subject over both
    [centres.RHJC]              # joint centres by named regressions (mocapfda.joint_centres)
    function = "davis_hip"      # davis_hip | bell_hip: lasi, rasi, sacr, side
    lasi = "LASI"
    rasi = "RASI"
    sacr = "SACR"
    side = "right"
    [centres.RKJC]
    function = "chord"          # chord: proximal, lateral, wand, width (a [subject] width)
    proximal = "RHJC"
    lateral = "RKNE"
    wand = "RTHI"
    width = "right_knee_width_mm"
    [segments.pelvis]           # a frame from two directions, any axes, flips with "-"
    primary = { axis = "y", from = "RASI", to = "LASI" }
    secondary = { axis = "x", from = "SACR", to = "MIDASIS" }
    [segments.r_foot]
    primary = { axis = "z", from = "RTOE", to = "RAJC" }
    secondary = { axis = "y", segment = "r_tibia", segment_axis = "y" }   # another segment's axis
    calibration = "line"        # Z turned onto the toe -> heel line (static foot offsets), from
    line = ["RTOE", "RHEE"]     # the static trial if given, else from the trial itself
    flat = true                 # optional: in the static trial the line is levelled first (the
                                # heel taken at the toe's height: Plug-in-Gait's flat-foot option)
    [joints.ankle_r]
    ...
    signs = [-1, 1, 1]
    offsets = [-90, 0, 0]       # degrees, added after the signs
    side = "right"              # with [cycles] side = "each"
    [cycles]
    side = "each"               # each joint cut at its own side's events
    heel = { left = "LHEE", right = "RHEE" }   # heel_contacts with side = "each"

Centres may use markers, virtual points and the centres above them; virtual
points come before centres and cannot use them.  A ``primary`` direction
runs between two points; a ``secondary`` between two points or along
another (earlier) segment's axis; the third axis completes a right-handed
frame (:func:`mocapfda.frames.axes_frames`).

Virtual points (``[virtual]``): ``mean`` of markers, or one ``marker``, each
with an optional ``offset`` (metres along the lab axes, applied after the
``[lab]`` turn).  A virtual point may use virtual points defined above it.
With an offset along a lab axis, or a marker of a neighbouring segment (a
joint centre, say) as the plane point, two-marker segments work, as labs
with sparse marker sets need.

Examples
--------
>>> model = load_model("robot_arm")
>>> model.name, list(model.segments), list(model.joints)
('robot arm', ['rb1', 'rb2'], ['elbow'])
>>> model.joints["elbow"].variables
('elbow.flexion', 'elbow.phi', 'elbow.psi')
"""

from __future__ import annotations

import difflib
import os
import sys
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from mocapfda.angles import SEQUENCES

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = [
    "BUILTIN_MODELS",
    "CENTRE_FUNCTIONS",
    "HEEL_DETECTORS",
    "MEASUREMENTS",
    "Centre",
    "CycleSpec",
    "Direction",
    "Joint",
    "MarkerModel",
    "ModelError",
    "Segment",
    "VirtualPoint",
    "load_model",
    "parse_model",
    "read_model",
]

#: Models shipped with the package (``load_model(name)``), the simulations' marker sets.
BUILTIN_MODELS: tuple[str, ...] = ("robot_arm", "lower_limb", "plug_in_gait_lower")

LAB = "lab"
#: Heel-strike rules ``[cycles] detector`` may name (``method = "heel_contacts"``): Zeni et al. (2008),
#: the default, and Desailly et al. (2009)'s high-pass rule (:mod:`mocapfda.gait_events`).
HEEL_DETECTORS: tuple[str, ...] = ("zeni", "highpass")
_AXIS_NAMES = ("x", "y", "z", "-x", "-y", "-z", "+x", "+y", "+z")


class ModelError(ValueError):
    """A marker-model file that is not valid (the message names the key and the fix)."""


@dataclass(frozen=True)
class VirtualPoint:
    """A point made from markers: the mean of ``markers`` plus ``offset`` (lab metres)."""

    name: str
    markers: tuple[str, ...]
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Direction:
    """A segment axis along ``start -> end`` (points), or along another segment's axis."""

    axis: str
    start: str = ""
    end: str = ""
    segment: str = ""
    segment_axis: str = ""


@dataclass(frozen=True)
class Centre:
    """A joint centre made by a named regression (``[centres.<name>]``; :mod:`mocapfda.joint_centres`)."""

    name: str
    function: str
    points: Mapping[str, str]
    side: str | None = None
    width: str | None = None


@dataclass(frozen=True)
class Segment:
    """A segment frame: the arguments of :func:`mocapfda.frames.segment_frames` by point name, or two directions.

    With ``primary`` (and ``secondary``) the frame is
    :func:`mocapfda.frames.axes_frames` of the two directions and ``z_start``,
    ``z_end``, ``plane`` are empty.
    """

    name: str
    z_start: str
    z_end: str
    plane: str
    plane_axis: str = "x"
    origin: str = "z_start"
    calibration: str | None = None
    primary: Direction | None = None
    secondary: Direction | None = None
    line: tuple[str, str] | None = None
    flat: bool = False

    @property
    def points(self) -> tuple[str, ...]:
        """The point names the segment needs."""
        if self.primary is not None and self.secondary is not None:
            ends = [self.primary.start, self.primary.end, self.secondary.start, self.secondary.end]
            return tuple(p for p in ends if p) + (self.line or ())
        return (self.z_start, self.z_end, self.plane) + (self.line or ())


@dataclass(frozen=True)
class Joint:
    """A joint: child segment relative to parent (or the lab), decomposed by ``sequence``."""

    name: str
    parent: str
    child: str
    sequence: str
    names: tuple[str, str, str]
    signs: tuple[float, float, float] = (1.0, 1.0, 1.0)
    unwrap: bool = True
    offsets: tuple[float, float, float] = (0.0, 0.0, 0.0)
    side: str | None = None

    @property
    def variables(self) -> tuple[str, ...]:
        """Column names ``<joint>.<angle>`` of the joint's angles."""
        return tuple(f"{self.name}.{n}" for n in self.names)


@dataclass(frozen=True)
class CycleSpec:
    """How cycles are cut (``[cycles]``)."""

    method: str
    n_points: int = 101
    normalisation: str = "linear"
    side: str | None = None
    label: str = "Foot Strike"
    heel: str | None = None
    pelvis: str | None = None
    direction: str | None = None
    marker: str | None = None
    axis: str = "z"
    kind: str = "max"
    heels: Mapping[str, str] = field(default_factory=dict)
    detector: str = "zeni"

    def heel_of(self, side: str) -> str:
        """The heel point of ``side`` (``heel = {left = ..., right = ...}``, or the one ``heel``)."""
        return self.heels.get(side) or str(self.heel)


@dataclass(frozen=True)
class MarkerModel:
    """A validated marker model (see the module docstring for the file's schema)."""

    name: str
    segments: Mapping[str, Segment]
    joints: Mapping[str, Joint]
    cycles: CycleSpec | None
    virtual: Mapping[str, VirtualPoint] = field(default_factory=dict)
    up: str | None = None
    forward: str | None = None
    min_travel_m: float = 0.3
    max_gap_s: float = 0.1
    description: str = ""
    source: str = ""
    centres: Mapping[str, Centre] = field(default_factory=dict)
    subject: Mapping[str, float] = field(default_factory=dict)
    facing: tuple[str, str] | None = None

    @property
    def variables(self) -> tuple[str, ...]:
        """All angle columns, joint by joint."""
        return tuple(v for j in self.joints.values() for v in j.variables)

    @property
    def markers(self) -> tuple[str, ...]:
        """The recorded markers the model needs (virtual points resolved), in first-use order."""
        out: list[str] = []

        def need(point: str) -> None:
            if point in self.virtual:
                for m in self.virtual[point].markers:
                    need(m)
            elif point in self.centres:
                for m in self.centres[point].points.values():
                    need(m)
            elif point not in out:
                out.append(point)

        for _, point in self._uses():
            need(point)
        return tuple(out)

    def check_markers(self, available: Iterable[str], source: str = "the recording") -> None:
        """Raise :class:`ModelError` if a marker the model needs is not in ``available``.

        The message names the model key, the marker and the closest labels in the file.
        """
        have = list(available)
        have_set = set(have)
        missing: dict[str, list[str]] = {}  # marker -> the model keys that name it, every one reported
        for key, point in self._uses():
            for m, where in self._leaf_keys(point, key):
                if m not in have_set and where not in missing.setdefault(m, []):
                    missing[m].append(where)
        if not missing:
            return
        parts = []
        for m, keys in missing.items():
            close = difflib.get_close_matches(m, have, n=3, cutoff=0.4)
            hint = f"closest labels in the file: {', '.join(close)}" if close else "no close label in the file"
            parts.append(f"{' and '.join(keys)} names marker {m!r} ({hint})")
        listing = f"the file has {', '.join(have[:12])}{' ...' if len(have) > 12 else ''}"
        count = "a marker" if len(missing) == 1 else f"{len(missing)} markers"
        raise ModelError(
            f"{self.source or 'model'}: {'; '.join(parts)}: {count} {source} lacks ({listing}); "
            "fix the model file or the file's labels"
        )

    def _leaf_keys(self, point: str, key: str) -> list[tuple[str, str]]:
        """Recorded markers behind ``point``, each with the innermost key that names it (a centre's role)."""
        if point in self.virtual:
            return [lk for p in self.virtual[point].markers for lk in self._leaf_keys(p, f"virtual.{point}")]
        if point in self.centres:
            c = self.centres[point]
            return [lk for role, p in c.points.items() for lk in self._leaf_keys(p, f"centres.{c.name}.{role}")]
        return [(point, key)]

    def _leaves_of_segment(self, name: str) -> list[str]:
        """The recorded markers behind segment ``name``'s frame, in use order."""
        return sorted(_segment_leaves(self.segments[name], self.segments, self.virtual, self.centres))

    def _leaves(self, point: str) -> list[str]:
        if point in self.virtual:
            return [m for p in self.virtual[point].markers for m in self._leaves(p)]
        if point in self.centres:
            return [m for p in self.centres[point].points.values() for m in self._leaves(p)]
        return [point]

    def _uses(self) -> list[tuple[str, str]]:
        out = []
        for seg in self.segments.values():
            if seg.primary is not None and seg.secondary is not None:
                for k, d in (("primary", seg.primary), ("secondary", seg.secondary)):
                    out += [(f"segments.{seg.name}.{k}.{e}", getattr(d, e)) for e in ("start", "end") if getattr(d, e)]
            else:
                for k in ("z_start", "z_end", "plane"):
                    out.append((f"segments.{seg.name}.{k}", getattr(seg, k)))
            for p in seg.line or ():
                out.append((f"segments.{seg.name}.line", p))
        if self.facing is not None:
            out += [("lab.facing", p) for p in self.facing]
        if self.cycles is not None:
            for k in ("heel", "pelvis", "marker"):
                v = getattr(self.cycles, k)
                if v:
                    out.append((f"cycles.{k}", v))
            out += [(f"cycles.heel.{side}", h) for side, h in self.cycles.heels.items()]
        return out


# ---------------------------------------------------------------- parsing and validation

_TOP = {"model", "lab", "virtual", "centres", "subject", "segments", "joints", "cycles", "gaps"}
_MODEL_KEYS = {"name", "description"}
_LAB_KEYS = {"up", "forward", "min_travel_m", "facing"}
_GAP_KEYS = {"max_gap_s"}
_SEG_KEYS = {"z_start", "z_end", "plane", "plane_axis", "origin", "calibration", "primary", "secondary", "line", "flat"}
_JOINT_KEYS = {"parent", "child", "sequence", "names", "signs", "unwrap", "offsets", "side"}
_DIRECTION_KEYS = {"axis", "from", "to", "segment", "segment_axis"}

#: Subject measurements a model's ``[subject]`` table may give (millimetres), and the names Vicon
#: writes in a C3D file's PROCESSING group, which take precedence over the model's values.
MEASUREMENTS: dict[str, str] = {
    "marker_diameter_mm": "MarkerDiameter",
    "left_leg_length_mm": "LLegLength",
    "right_leg_length_mm": "RLegLength",
    "left_knee_width_mm": "LKneeWidth",
    "right_knee_width_mm": "RKneeWidth",
    "left_ankle_width_mm": "LAnkleWidth",
    "right_ankle_width_mm": "RAnkleWidth",
    "inter_asis_mm": "InterAsisDistance",
}

#: The joint-centre regressions of ``[centres]``: their point roles (see :mod:`mocapfda.joint_centres`).
CENTRE_FUNCTIONS: dict[str, tuple[str, ...]] = {
    "davis_hip": ("lasi", "rasi", "sacr"),
    "bell_hip": ("lasi", "rasi", "sacr"),
    "chord": ("proximal", "lateral", "wand"),
}
_CYCLE_KEYS = {
    "method",
    "detector",
    "side",
    "label",
    "heel",
    "pelvis",
    "direction",
    "marker",
    "axis",
    "kind",
    "n_points",
    "normalisation",
}
_VIRTUAL_KEYS = {"mean", "marker", "offset"}


def _err(src: str, msg: str) -> ModelError:
    return ModelError(f"{src}: {msg}")


def _unknown(src: str, where: str, table: Mapping[str, Any], allowed: set[str]) -> None:
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, sorted(allowed), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise _err(src, f"unknown key {where}{key!r}{hint}; allowed: {', '.join(sorted(allowed))}")


def _table(src: str, doc: Mapping[str, Any], key: str, required: bool = False) -> dict[str, Any]:
    value = doc.get(key)
    if value is None:
        if required:
            raise _err(src, f"missing table [{key}]")
        return {}
    if not isinstance(value, dict):
        raise _err(src, f"[{key}] must be a table, got {type(value).__name__}")
    return value


def _string(src: str, where: str, value: object) -> str:
    if not isinstance(value, str) or not value.strip():
        raise _err(src, f"{where} must be a non-empty string, got {value!r}")
    return value.strip()


def _axis(src: str, where: str, value: object, auto: bool = False) -> str:
    v = _string(src, where, value).lower()
    if v in _AXIS_NAMES or (auto and v == "auto"):
        return v
    raise _err(src, f"{where} must be one of x, y, z, -x, -y, -z{' or auto' if auto else ''}, got {value!r}")


def _number(src: str, where: str, value: object, lo: float = 0.0) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value >= lo:
        raise _err(src, f"{where} must be a number >= {lo:g}, got {value!r}")
    return float(value)


def parse_model(doc: Mapping[str, Any], source: str = "model") -> MarkerModel:
    """Validate a parsed TOML document and build the :class:`MarkerModel`.

    Raises
    ------
    ModelError
        On the first problem: an unknown key (with the closest allowed one),
        a missing required key, a joint naming an unknown segment, a bad
        sequence, a bad axis, method or value.
    """
    src = source
    _unknown(src, "", doc, _TOP)
    meta = _table(src, doc, "model", required=True)
    _unknown(src, "in [model]: ", meta, _MODEL_KEYS)
    name = _string(src, "model.name", meta.get("name"))
    lab = _table(src, doc, "lab")
    _unknown(src, "in [lab]: ", lab, _LAB_KEYS)
    up = _axis(src, "lab.up", lab["up"]) if "up" in lab else None
    facing = None
    if "forward" in lab and str(lab["forward"]).strip().lower() == "facing":
        forward: str | None = "facing"
        f = lab.get("facing")
        if not isinstance(f, dict) or set(f) != {"left", "right"}:
            raise _err(
                src,
                'lab.forward = "facing" needs lab.facing = { left = "LASI", right = "RASI" } (a left and a right '
                "point: forward is the horizontal file axis closest to (left - right) x up)",
            )
        facing = (_string(src, "lab.facing.left", f["left"]), _string(src, "lab.facing.right", f["right"]))
    else:
        forward = _axis(src, "lab.forward", lab["forward"], auto=True) if "forward" in lab else None
        if "facing" in lab:
            raise _err(src, 'lab.facing is used only with lab.forward = "facing"; remove it or set forward')
    if (up is None) != (forward is None):
        raise _err(src, "[lab] needs both up and forward (or neither, to keep the file's axes)")
    if (
        up is not None
        and forward is not None
        and forward not in ("auto", "facing")
        and up.lstrip("+-") == forward.lstrip("+-")
    ):
        raise _err(
            src,
            f"lab.forward = {forward!r} and lab.up = {up!r} are the same file axis; forward must be a horizontal "
            f"axis of the file (one of {', '.join(a for a in ('x', 'y', 'z') if a != up.lstrip('+-'))}, with a sign), "
            'or "auto"',
        )
    min_travel = _number(src, "lab.min_travel_m", lab.get("min_travel_m", 0.3))
    gaps = _table(src, doc, "gaps")
    _unknown(src, "in [gaps]: ", gaps, _GAP_KEYS)
    max_gap = _number(src, "gaps.max_gap_s", gaps.get("max_gap_s", 0.1))

    virtual: dict[str, VirtualPoint] = {}
    for vname, spec in _table(src, doc, "virtual").items():
        where = f"virtual.{vname}"
        if not isinstance(spec, dict):
            raise _err(src, f'{where} must be an inline table like {{ mean = ["A", "B"] }}')
        _unknown(src, f"in {where}: ", spec, _VIRTUAL_KEYS)
        if ("mean" in spec) == ("marker" in spec):
            raise _err(src, f'{where} needs exactly one of mean = [...] or marker = "..."')
        if "mean" in spec:
            ms = spec["mean"]
            if not isinstance(ms, list) or not ms or not all(isinstance(m, str) and m.strip() for m in ms):
                raise _err(src, f"{where}.mean must be a non-empty list of marker names, got {ms!r}")
            members = tuple(m.strip() for m in ms)
        else:
            members = (_string(src, f"{where}.marker", spec["marker"]),)
        if vname in members:
            raise _err(src, f"{where} uses itself")
        offset = spec.get("offset", [0.0, 0.0, 0.0])
        if (
            not isinstance(offset, list)
            or len(offset) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in offset)
        ):
            raise _err(src, f"{where}.offset must be three numbers (metres along lab X, Y, Z), got {offset!r}")
        virtual[vname] = VirtualPoint(vname, members, tuple(float(v) for v in offset))  # type: ignore[arg-type]
    names_so_far: set[str] = set()
    for vname, vp in virtual.items():  # a virtual point may use only the ones above it
        later = [m for m in vp.markers if m in virtual and m not in names_so_far]
        if later:
            raise _err(src, f"virtual.{vname} uses {later[0]!r}, defined later (or circularly); move it above")
        names_so_far.add(vname)

    subject: dict[str, float] = {}
    for key, value in _table(src, doc, "subject").items():
        if key not in MEASUREMENTS:
            close = difflib.get_close_matches(key, list(MEASUREMENTS), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise _err(src, f"unknown key in [subject]: {key!r}{hint}; allowed: {', '.join(MEASUREMENTS)}")
        subject[key] = _number(src, f"subject.{key}", value, lo=0.0)
        if subject[key] <= 0:
            raise _err(src, f"subject.{key} must be a positive length in millimetres, got {value!r}")

    centres: dict[str, Centre] = {}
    for cname, spec in _table(src, doc, "centres").items():
        where = f"centres.{cname}"
        if not isinstance(spec, dict):
            raise _err(src, f'{where} must be a table like {{ function = "chord", proximal = ..., ... }}')
        if cname in virtual:
            raise _err(src, f"{where}: {cname!r} is already a virtual point; give the centre another name")
        function = _string(src, f"{where}.function", spec.get("function"))
        if function not in CENTRE_FUNCTIONS:
            raise _err(src, f"{where}.function must be one of {', '.join(CENTRE_FUNCTIONS)}, got {function!r}")
        roles = CENTRE_FUNCTIONS[function]
        allowed = {"function", *roles, *(("side",) if function.endswith("_hip") else ("width",))}
        _unknown(src, f"in [{where}]: ", spec, allowed)
        pts = {}
        for role in roles:
            if role not in spec:
                raise _err(src, f"{where}: function {function!r} needs {role} (a marker or point name)")
            pts[role] = _string(src, f"{where}.{role}", spec[role])
            if pts[role] == cname:
                raise _err(src, f"{where} uses itself")
        later = [p for p in pts.values() if p in _table(src, doc, "centres") and p not in centres]
        if later:
            raise _err(src, f"{where} uses {later[0]!r}, defined later (or circularly); move it above")
        side = width = None
        if function.endswith("_hip"):
            side = _string(src, f"{where}.side", spec.get("side")).lower()
            if side not in ("left", "right"):
                raise _err(src, f"{where}.side must be left or right, got {spec.get('side')!r}")
        else:
            width = _string(src, f"{where}.width", spec.get("width"))
            if width not in MEASUREMENTS or "width" not in width:
                widths = [k for k in MEASUREMENTS if "width" in k]
                raise _err(src, f"{where}.width must name a subject measurement: {', '.join(widths)}; got {width!r}")
        centres[cname] = Centre(cname, function, pts, side, width)

    segments: dict[str, Segment] = {}
    seg_tables = _table(src, doc, "segments", required=True)
    if not seg_tables:
        raise _err(src, "[segments] is empty; define at least one segment")
    for sname, spec in seg_tables.items():
        where = f"segments.{sname}"
        if sname == LAB:
            raise _err(src, f"{where}: 'lab' is reserved for the laboratory frame")
        if not isinstance(spec, dict):
            raise _err(src, f"{where} must be a table")
        _unknown(src, f"in [{where}]: ", spec, _SEG_KEYS)
        cal = spec.get("calibration")
        if cal is not None and cal not in ("static", "line"):
            raise _err(src, f'{where}.calibration must be "static" or "line" (or absent), got {cal!r}')
        line = None
        if cal == "line":
            ln = spec.get("line")
            if not isinstance(ln, list) or len(ln) != 2 or not all(isinstance(v, str) and v.strip() for v in ln):
                raise _err(
                    src,
                    f'{where}: calibration = "line" needs line = ["FROM", "TO"], two points whose line the '
                    f"segment's Z axis is turned onto (e.g. the toe and heel markers), got {ln!r}",
                )
            line = (ln[0].strip(), ln[1].strip())
        elif "line" in spec:
            raise _err(src, f'{where}.line is used only with calibration = "line"')
        flat = spec.get("flat", False)
        if not isinstance(flat, bool):
            raise _err(src, f"{where}.flat must be true or false, got {flat!r}")
        if flat and (cal != "line" or up is None):
            raise _err(
                src,
                f'{where}.flat = true (the line levelled in the static trial: a flat foot) needs calibration = "line" '
                "and a [lab] table with up (the static trial's vertical)",
            )
        if "primary" in spec or "secondary" in spec:
            mixed = [k for k in ("z_start", "z_end", "plane", "plane_axis", "origin") if k in spec]
            if mixed:
                raise _err(src, f"[{where}] mixes primary/secondary with {', '.join(mixed)}; use one form")
            dirs = [_direction(src, f"{where}.{k}", spec.get(k)) for k in ("primary", "secondary")]
            if dirs[0].segment:
                raise _err(src, f"{where}.primary must run between two points (from, to), not along a segment")
            if dirs[0].axis.lstrip("+-") == dirs[1].axis.lstrip("+-"):
                raise _err(src, f"{where}: primary and secondary are both axis {dirs[0].axis.lstrip('+-')}")
            if dirs[1].segment and dirs[1].segment not in segments:
                raise _err(
                    src,
                    f"{where}.secondary.segment {dirs[1].segment!r} is not a segment defined above; "
                    f"segments so far: {', '.join(segments) or 'none'}",
                )
            if dirs[1].segment and segments[dirs[1].segment].calibration == "static":
                # its axes are technical in the static trial and anatomical after it: no one frame to follow
                raise _err(
                    src,
                    f'{where}.secondary follows segment {dirs[1].segment!r}, which has calibration = "static"; '
                    "follow a segment built from markers or centres only, or give from and to points",
                )
            segments[sname] = Segment(
                sname, "", "", "", calibration=cal, primary=dirs[0], secondary=dirs[1], line=line, flat=flat
            )
            continue
        for k in ("z_start", "z_end", "plane"):
            if k not in spec:
                raise _err(src, f"[{where}] lacks {k} (a marker or virtual point name), or give primary and secondary")
        plane_axis = _string(src, f"{where}.plane_axis", spec.get("plane_axis", "x")).lower()
        if plane_axis not in ("x", "y"):
            raise _err(src, f"{where}.plane_axis must be 'x' or 'y', got {plane_axis!r}")
        origin = _string(src, f"{where}.origin", spec.get("origin", "z_start"))
        if origin not in ("z_start", "z_end", "midpoint", "plane"):
            raise _err(src, f"{where}.origin must be z_start, z_end, midpoint or plane, got {origin!r}")
        segments[sname] = Segment(
            sname,
            _string(src, f"{where}.z_start", spec["z_start"]),
            _string(src, f"{where}.z_end", spec["z_end"]),
            _string(src, f"{where}.plane", spec["plane"]),
            plane_axis,
            origin,
            cal,
            line=line,
            flat=flat,
        )

    joints: dict[str, Joint] = {}
    for jname, spec in _table(src, doc, "joints", required=True).items():
        where = f"joints.{jname}"
        if not isinstance(spec, dict):
            raise _err(src, f"{where} must be a table")
        _unknown(src, f"in [{where}]: ", spec, _JOINT_KEYS)
        ends = []
        for k in ("parent", "child"):
            seg = _string(src, f"{where}.{k}", spec.get(k))
            if seg != LAB and seg not in segments:
                close = difflib.get_close_matches(seg, list(segments), n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise _err(
                    src, f"{where}.{k} names unknown segment {seg!r}{hint}; segments: {', '.join(segments)}, or 'lab'"
                )
            ends.append(seg)
        if ends[0] == ends[1]:
            raise _err(src, f"{where}: parent and child are the same segment {ends[0]!r}")
        seq = _string(src, f"{where}.sequence", spec.get("sequence")).lower()
        if seq not in SEQUENCES:
            raise _err(
                src, f"{where}.sequence {spec.get('sequence')!r} is not one of the 12 sequences: {', '.join(SEQUENCES)}"
            )
        names = spec.get("names")
        if not isinstance(names, list) or len(names) != 3 or not all(isinstance(n, str) and n.strip() for n in names):
            raise _err(
                src,
                f'{where}.names must be three angle names, e.g. ["flexion", "adduction", "rotation"], got {names!r}',
            )
        if len(set(names)) != 3 or any("." in n for n in names):
            raise _err(src, f"{where}.names must be three different names without dots, got {names!r}")
        signs = spec.get("signs", [1, 1, 1])
        if (
            not isinstance(signs, list)
            or len(signs) != 3
            or any(s not in (1, -1) or isinstance(s, bool) for s in signs)
        ):
            raise _err(src, f"{where}.signs must be three of 1 or -1, got {signs!r}")
        unwrap = spec.get("unwrap", True)
        if not isinstance(unwrap, bool):
            raise _err(src, f"{where}.unwrap must be true or false, got {unwrap!r}")
        if "." in jname:
            raise _err(src, f"joint name {jname!r} must not contain a dot (columns are <joint>.<angle>)")
        offsets = spec.get("offsets", [0, 0, 0])
        if (
            not isinstance(offsets, list)
            or len(offsets) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) <= 360 for v in offsets)
        ):
            raise _err(src, f"{where}.offsets must be three numbers of degrees (-360 to 360), got {offsets!r}")
        jside = spec.get("side")
        if jside is not None:
            jside = _string(src, f"{where}.side", jside).lower()
            if jside not in ("left", "right"):
                raise _err(src, f"{where}.side must be left or right, got {spec.get('side')!r}")
        a, b, c = (n.strip() for n in names)
        sa, sb, sc = (float(s) for s in signs)
        oa, ob, oc = (float(v) for v in offsets)
        joints[jname] = Joint(jname, ends[0], ends[1], seq, (a, b, c), (sa, sb, sc), unwrap, (oa, ob, oc), jside)
    if not joints:
        raise _err(src, "[joints] is empty; define at least one joint")
    _refuse_rigid_joints(src, joints, segments, virtual, centres)

    cycles = None
    cyc = _table(src, doc, "cycles")
    if cyc:
        _unknown(src, "in [cycles]: ", cyc, _CYCLE_KEYS)
        method = _string(src, "cycles.method", cyc.get("method"))
        if method not in ("events", "heel_contacts", "extremum"):
            raise _err(src, f"cycles.method must be events, heel_contacts or extremum, got {method!r}")
        n_points = cyc.get("n_points", 101)
        if isinstance(n_points, bool) or not isinstance(n_points, int) or n_points < 2:
            raise _err(src, f"cycles.n_points must be an integer >= 2, got {n_points!r}")
        norm = _string(src, "cycles.normalisation", cyc.get("normalisation", "linear"))
        if norm not in ("linear", "dtw"):
            raise _err(src, f"cycles.normalisation must be linear or dtw, got {norm!r}")
        side = cyc.get("side")
        if side is not None:
            side = _string(src, "cycles.side", side).lower()
            if side not in ("left", "right", "each"):
                raise _err(src, f"cycles.side must be left, right or each, got {side!r}")
        heels: dict[str, str] = {}
        if isinstance(cyc.get("heel"), dict):
            h = cyc["heel"]
            if side != "each" or set(h) != {"left", "right"}:
                raise _err(
                    src,
                    'cycles.heel = { left = "LHEE", right = "RHEE" } goes with cycles.side = "each" and needs both '
                    'sides; with one side give one heel, heel = "RHEE"',
                )
            heels = {k: _string(src, f"cycles.heel.{k}", v) for k, v in h.items()}
        if side == "each":
            if method == "extremum":
                raise _err(src, 'cycles.side = "each" works with method events or heel_contacts, not extremum')
            if method == "heel_contacts" and not heels:
                raise _err(src, 'cycles.side = "each" with heel_contacts needs heel = { left = "...", right = "..." }')
            unsided = [j for j, jt in joints.items() if jt.side is None]
            if unsided:
                raise _err(
                    src,
                    f'cycles.side = "each" cuts each joint at its own side\'s events: give joints.{unsided[0]}.side '
                    f"(left or right){f' and {len(unsided) - 1} more' if len(unsided) > 1 else ''}",
                )
        need = {"events": ("side",), "heel_contacts": ("heel", "pelvis"), "extremum": ("marker",)}[method]
        for k in need:
            if k not in cyc:
                raise _err(src, f"cycles.method = {method!r} needs cycles.{k}")
        detector = _string(src, "cycles.detector", cyc.get("detector", "zeni")).lower()
        if detector not in HEEL_DETECTORS:
            raise _err(
                src,
                f"cycles.detector must be {' or '.join(HEEL_DETECTORS)} (the heel-strike rule of heel_contacts; "
                f"docs/gait_events.md), got {cyc.get('detector')!r}",
            )
        if "detector" in cyc and method != "heel_contacts":
            raise _err(src, f'cycles.detector is used only with cycles.method = "heel_contacts", not {method!r}')
        kind = _string(src, "cycles.kind", cyc.get("kind", "max"))
        if kind not in ("max", "min"):
            raise _err(src, f"cycles.kind must be max or min, got {kind!r}")
        axis = _string(src, "cycles.axis", cyc.get("axis", "z")).lower()
        if axis not in ("x", "y", "z"):
            raise _err(src, f"cycles.axis must be x, y or z, got {axis!r}")
        cycles = CycleSpec(
            method,
            n_points,
            norm,
            side,
            _string(src, "cycles.label", cyc.get("label", "Foot Strike")),
            _string(src, "cycles.heel", cyc["heel"]) if "heel" in cyc and not heels else None,
            _string(src, "cycles.pelvis", cyc["pelvis"]) if "pelvis" in cyc else None,
            _axis(src, "cycles.direction", cyc["direction"]) if "direction" in cyc else None,
            _string(src, "cycles.marker", cyc["marker"]) if "marker" in cyc else None,
            axis,
            kind,
            heels,
            detector,
        )
    return MarkerModel(
        name,
        segments,
        joints,
        cycles,
        virtual,
        up,
        forward,
        min_travel,
        max_gap,
        str(meta.get("description", "")),
        source,
        centres,
        subject,
        facing,
    )


def _segment_leaves(
    seg: Segment,
    segments: Mapping[str, Segment],
    virtual: Mapping[str, VirtualPoint],
    centres: Mapping[str, Centre],
) -> frozenset[str]:
    """The recorded markers behind a segment's frame (virtual points, centres and followed segments resolved)."""

    def leaves(point: str) -> list[str]:
        if point in virtual:
            return [m for p in virtual[point].markers for m in leaves(p)]
        if point in centres:
            return [m for p in centres[point].points.values() for m in leaves(p)]
        return [point]

    out = [m for p in seg.points for m in leaves(p)]
    if seg.secondary is not None and seg.secondary.segment:
        out += _segment_leaves(segments[seg.secondary.segment], segments, virtual, centres)
    return frozenset(out)


def _refuse_rigid_joints(
    src: str,
    joints: Mapping[str, Joint],
    segments: Mapping[str, Segment],
    virtual: Mapping[str, VirtualPoint],
    centres: Mapping[str, Centre],
) -> None:
    """Refuse a joint whose two segments are made from the same markers (issue 28).

    Two frames built from one set of markers move as one rigid body, so the
    joint's rotation is constant (0 when both use the same definition): a knee
    angle of 0 everywhere, with no error, is what a thigh copied from the shank's
    markers gave.  A segment on the lab frame is never refused.
    """
    for joint in joints.values():
        if LAB in (joint.parent, joint.child):
            continue
        parent, child = segments[joint.parent], segments[joint.child]
        a = _segment_leaves(parent, segments, virtual, centres)
        b = _segment_leaves(child, segments, virtual, centres)
        if a != b:
            continue
        same = (parent.z_start, parent.z_end, parent.plane, parent.plane_axis, parent.primary, parent.secondary) == (
            child.z_start,
            child.z_end,
            child.plane,
            child.plane_axis,
            child.primary,
            child.secondary,
        )
        what = "the same frame (identical definitions)" if same else "the same markers"
        raise _err(
            src,
            f"joints.{joint.name}: parent segment {joint.parent!r} and child segment {joint.child!r} are built from "
            f"{what}, {', '.join(sorted(a))}, so they move as one rigid body and every angle of the joint would be "
            f"constant ({'0' if same else 'a fixed offset'}); give segments.{joint.child} (or segments.{joint.parent}) "
            "the markers of its own segment",
        )


def _direction(src: str, where: str, spec: object) -> Direction:
    if not isinstance(spec, dict):
        raise _err(
            src,
            f'{where} must be a table like {{ axis = "z", from = "KJC", to = "HJC" }} or '
            f'{{ axis = "y", segment = "tibia", segment_axis = "y" }}, got {spec!r}',
        )
    _unknown(src, f"in {where}: ", spec, _DIRECTION_KEYS)
    axis = _axis(src, f"{where}.axis", spec.get("axis"))
    if "segment" in spec:
        if "from" in spec or "to" in spec:
            raise _err(src, f"{where}: give either from and to, or segment and segment_axis")
        return Direction(
            axis,
            segment=_string(src, f"{where}.segment", spec["segment"]),
            segment_axis=_axis(src, f"{where}.segment_axis", spec.get("segment_axis", "z")),
        )
    for k in ("from", "to"):
        if k not in spec:
            raise _err(src, f"{where} lacks {k} (a point name)")
    a, b = _string(src, f"{where}.from", spec["from"]), _string(src, f"{where}.to", spec["to"])
    if a == b:
        raise _err(src, f"{where}: from and to are the same point {a!r}")
    return Direction(axis, a, b)


def read_model(path: str | os.PathLike[str]) -> MarkerModel:
    """Read and validate a marker-model TOML file (see the module docstring).

    Raises
    ------
    ModelError
        If the file is missing, not TOML, or not a valid model; the message
        names the file and the key.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ModelError(f"{p}: no such model file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ModelError(f"{p}: cannot read the model file ({exc})") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"{p}: not valid TOML ({exc})") from None
    return parse_model(doc, str(p))


def load_model(name_or_path: str | os.PathLike[str]) -> MarkerModel:
    """A built-in model by name (:data:`BUILTIN_MODELS`), or a model file by path."""
    if str(name_or_path) in BUILTIN_MODELS:
        ref = resources.files("mocapfda.models").joinpath(f"{name_or_path}.toml")
        return parse_model(tomllib.loads(ref.read_text(encoding="utf-8")), f"mocapfda/models/{name_or_path}.toml")
    p = Path(name_or_path)
    if not p.exists():
        # a mistyped built-in name ("lower-limb") or a built-in asked for as a file ("robot_arm.toml"):
        # say which built-in was probably meant instead of only "no such model file"
        close = difflib.get_close_matches(p.stem.replace("-", "_").lower(), BUILTIN_MODELS, n=1, cutoff=0.6)
        if close:
            raise ModelError(
                f"{name_or_path}: no such model file, and not a built-in model; did you mean the built-in "
                f"{close[0]!r}? (built-in models: {', '.join(BUILTIN_MODELS)})"
            )
    return read_model(name_or_path)
