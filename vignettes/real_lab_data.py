# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Real lab data with a shipped model
#
# Can a lab trust mocapfda's angles and events on its own Vicon files? One real treadmill walk,
# `tests/data/real/treadmill_events.c3d` (gaitalytics 0.2.2, MIT), carries everything needed to
# check: the 16 Plug-in-Gait lower-body markers and the subject's measurements, **Vicon's own
# Plug-in-Gait angles** (`RKneeAngles`, ...), the operator's **annotated** foot strikes and foot offs,
# and the two belts' **force plates**. We compute the angles with the shipped model
# `load_model("plug_in_gait_lower")` and the events with each of the three marker methods, and
# compare both with what the file says.
#
# The question of this page: *how far are mocapfda's angles and events from the lab's own?* The
# answer is a root-mean-square difference in degrees per angle, and a timing error in
# milliseconds per event, each computed below.

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from mocapfda.gait_events import DEFAULT_METHOD, METHODS, gait_events
from mocapfda.io import assign_feet, plate_contacts, read_force_plates, read_recording
from mocapfda.model import load_model
from mocapfda.sessions import recording_angles

try:  # a notebook kernel or python -m vignettes.render, started in the repository root
    from vignettes._pages import show, take_home
except ImportError:  # python vignettes/NAME.py: the vignette's own folder is on sys.path
    from _pages import show, take_home

ROOT = Path.cwd() if (Path.cwd() / "tests" / "data").exists() else Path(__file__).resolve().parents[1]
FILE = ROOT / "tests" / "data" / "real" / "treadmill_events.c3d"
rec = read_recording(FILE)
model = load_model("plug_in_gait_lower")
print(f"{FILE.name}: {rec.n_frames} frames at {rec.rate:.0f} Hz ({rec.n_frames / rec.rate:.1f} s)")
print("subject measurements in PROCESSING (mm):", {k: round(v, 1) for k, v in rec.meta["processing"].items()})

# %% [markdown]
# ## 1. Angles: the shipped model against Vicon's Plug-in-Gait
#
# `recording_angles` returns one column per `<joint>_<side>.<angle>` in degrees. Vicon's outputs
# hold the same three angles of a joint in the order x, y, z: for the hip and knee that is
# flexion (+), adduction (+) and internal rotation (+); for the ankle dorsiflexion (+), inversion
# (+) and internal rotation (+). The difference is taken modulo 360 degrees (a rotation near
# +-180 is one angle, not two).

# %%
angles = recording_angles(rec, model)
PIG = {
    "Pelvis": ("pelvis", ("tilt", "obliquity", "rotation")),
    "Hip": ("hip", ("flexion", "adduction", "rotation")),
    "Knee": ("knee", ("flexion", "adduction", "rotation")),
    "Ankle": ("ankle", ("dorsiflexion", "inversion", "rotation")),
}


def rmse_deg(a: np.ndarray, b: np.ndarray) -> float:
    d = (a - b + 180.0) % 360.0 - 180.0
    return float(np.sqrt(np.nanmean(d**2)))


rows = []
for output, (joint, names) in PIG.items():
    for side in ("R", "L"):
        ref = rec.outputs[f"{side}{output}Angles"]
        for k, name in enumerate(names):
            ours = angles[f"{joint}_{side.lower()}.{name}"].to_numpy()
            rows.append((output, side, name, rmse_deg(ours, ref[:, k]), float(np.nanstd(ref[:, k]))))
print(f"{'joint':<7}{'side':<5}{'angle':<13}{'RMSE (deg)':>11}{'SD of Vicon (deg)':>19}")
for output, side, name, rmse, sd in rows:
    print(f"{output:<7}{side:<5}{name:<13}{rmse:>11.3f}{sd:>19.1f}")
sagittal = [r[3] for r in rows if r[2] in ("flexion", "dorsiflexion")]
others = [r[3] for r in rows if r[0] != "Pelvis" and r[2] not in ("flexion", "dorsiflexion")]
print(f"\nsagittal (hip, knee flexion; ankle dorsiflexion): largest RMSE {max(sagittal):.3f} deg")
print(f"frontal and transverse (hip, knee, ankle): largest RMSE {max(others):.3f} deg")

# %% [markdown]
# The sagittal angles, the ones most gait reports rest on, agree to a few hundredths to a tenth of
# a degree, against a range of motion of tens of degrees. The largest difference is the right
# ankle's rotation (about 1.3 degrees): that angle depends on the foot's long axis, which
# Plug-in-Gait takes from a static trial this file does not have (`docs/plug_in_gait.md`).
# The figure puts the right knee flexion over the whole walk beside its difference from Vicon's.

# %%
t = angles["time"].to_numpy()
ours = angles["knee_r.flexion"].to_numpy()
vicon = rec.outputs["RKneeAngles"][:, 0]
fig, (top, bottom) = plt.subplots(2, 1, figsize=(10, 5), sharex=True, height_ratios=(3, 1.4))
top.plot(t, vicon, color="0.6", lw=3, label="Vicon Plug-in-Gait (RKneeAngles x)")
top.plot(t, ours, color="C0", lw=1, label='mocapfda, load_model("plug_in_gait_lower")')
top.set_ylabel("right knee flexion (deg, + flexed)")
top.legend(loc="upper right", fontsize=8)
bottom.plot(t, (ours - vicon + 180) % 360 - 180, color="C3", lw=1)
bottom.axhline(0, color="k", lw=0.5)
bottom.set_ylabel("mocapfda - Vicon (deg)")
bottom.set_xlabel("time in the file (s)")
fig.tight_layout()
show(fig)

# %% [markdown]
# ## 2. Events: three marker methods against the annotation and the force plates
#
# The file's `EVENT` group holds the operator's foot strikes and foot offs. The treadmill's two
# belts are force plates; a contact starts where the vertical force rises above 20 N
# (`plate_contacts`) and is given to the foot whose markers are nearest its centre of pressure
# (`assign_feet`). A contact about twice as long as the others is both feet on one belt; it has no
# single strike and is left out. Each method's events are matched to the nearest reference event;
# error = detected - reference, negative means early.

# %%
m = rec.markers
pelvis = np.mean([m[n] for n in ("LASI", "RASI", "LPSI", "RPSI")], axis=0)
feet = {"left_heel": m["LHEE"], "left_toe": m["LMT2"], "right_heel": m["RHEE"], "right_toe": m["RMT2"]}
ms = 1000.0 / rec.rate

annotated = {
    (side, kind): rec.event_frames(label, side)
    for side in ("left", "right")
    for kind, label in (("strikes", "Foot Strike"), ("toe_offs", "Foot Off"))
}
plates = read_force_plates(FILE)
contacts = [c for p in plates for c in plate_contacts(p)]
contacts = assign_feet(
    contacts, plates, {"left": 0.5 * (m["LHEE"] + m["LMT2"]), "right": 0.5 * (m["RHEE"] + m["RMT2"])}, rec.rate
)
median_contact = float(np.median([c.off - c.on for c in contacts]))
clean = [c for c in contacts if c.off - c.on < 1.15 * median_contact]
plated = {
    (side, kind): np.array([getattr(c, attr) for c in clean if c.foot == side]) * rec.rate
    for side in ("left", "right")
    for kind, attr in (("strikes", "on"), ("toe_offs", "off"))
}
print(f"force plates: {len(plates)}, contacts {len(contacts)}, kept {len(clean)} (one foot each)")


def matched_errors(found: np.ndarray, reference: np.ndarray, tol: float = 30.0) -> np.ndarray:
    """found - reference (frames) for each reference event, its nearest detection within tol frames."""
    if found.size == 0 or reference.size == 0:
        return np.array([])
    d = found[:, None] - reference[None, :]
    e = d[np.abs(d).argmin(axis=0), np.arange(reference.size)]
    return e[np.abs(e) < tol]


errors = {}
for method in METHODS:
    ev = gait_events(pelvis, rec.rate, method=method, **feet)
    for ref_name, ref in (("annotation", annotated), ("force plates", plated)):
        for kind in ("strikes", "toe_offs"):
            e = np.concatenate([matched_errors(getattr(ev, kind)[s], ref[(s, kind)]) for s in ("left", "right")])
            n_ref = sum(ref[(s, kind)].size for s in ("left", "right"))
            errors[(method, ref_name, kind)] = (e * ms, n_ref)
print(f"{'method':<10}{'reference':<14}{'event':<10}{'n/ref':>7}{'median (ms)':>13}{'max |e| (ms)':>14}")
for (method, ref_name, kind), (e, n_ref) in errors.items():
    label = "strike" if kind == "strikes" else "toe-off"
    print(f"{method:<10}{ref_name:<14}{label:<10}{e.size:>3}/{n_ref:<3}{np.median(e):>+13.1f}{np.abs(e).max():>14.1f}")

plates_vs_annotation = np.concatenate(
    [matched_errors(plated[(s, "strikes")], annotated[(s, "strikes")]) for s in ("left", "right")]
)
print(
    f"the plates' loading onsets against the annotated strikes: median {np.median(plates_vs_annotation) * ms:+.1f} ms, "
    f"max |difference| {np.abs(plates_vs_annotation).max() * ms:.1f} ms ({plates_vs_annotation.size} strikes)"
)

# %% [markdown]
# The annotation and the plates agree with each other within two frames, half a frame in the median
# (the last line), so the two references tell one story for the strikes. Every marker method
# finds strikes a few frames *early* (Desailly's high-pass and Zeni's rule) or *late* (the
# foot-velocity rule), consistently: the spread around each median is small, so most of the
# error is an offset. Toe-offs against the plates come 15-20 ms before the plates' release (the
# 20 N threshold is crossed after the operator's foot off), and each method has one toe-off about
# 100 ms off: a stride where the other foot steps onto the same belt before this one leaves, so
# the plate's contact ends late (`docs/gait_events.md`).

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
for ax, kind, title in zip(axes, ("strikes", "toe_offs"), ("heel strike", "toe-off")):
    for i, method in enumerate(METHODS):
        for j, (ref_name, marker) in enumerate((("annotation", "o"), ("force plates", "s"))):
            e, _ = errors[(method, ref_name, kind)]
            x = i + (j - 0.5) * 0.3 + np.linspace(-0.06, 0.06, e.size)
            ax.plot(x, e, marker, ms=4, alpha=0.7, color=f"C{j}", label=ref_name if i == 0 else None)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xticks(range(len(METHODS)), [f"{m_}{' (default)' if m_ == DEFAULT_METHOD else ''}" for m_ in METHODS])
    ax.set_title(title)
    ax.set_xlabel("method")
axes[0].set_ylabel("detected - reference (ms; - early)")
axes[0].legend(fontsize=8)
fig.tight_layout()
show(fig)

# %% [markdown]
# ## 3. What it means for the curves
#
# An event 25 ms early on a stride of about 1.1 s shifts a time-normalised cycle by about 2 % of the
# cycle. The figure shows the right knee flexion cut at the annotated strikes and at the default
# method's, each time-normalised to 101 points. If the events only shift the cycle, moving the
# second mean back by that shift should remove most of the difference; the last line checks it.

# %%
default = gait_events(pelvis, rec.rate, method=DEFAULT_METHOD, **feet)


def cycles(signal: np.ndarray, strikes: np.ndarray, n: int = 101) -> np.ndarray:
    """Every stride between consecutive strikes, linearly time-normalised to n points."""
    frames = np.arange(signal.size, dtype=float)
    out = [
        np.interp(np.linspace(a, b, n), frames, signal)
        for a, b in zip(strikes[:-1], strikes[1:])
        if b < signal.size - 1
    ]
    return np.array(out)


by_annotation = cycles(ours, annotated[("right", "strikes")])
by_method = cycles(ours, default.strikes["right"])
stride_s = np.diff(annotated[("right", "strikes")]) / rec.rate
pct = np.linspace(0, 100, 101)
fig, ax = plt.subplots(figsize=(7, 4))
for curves, colour, label in (
    (by_annotation, "C0", "cut at the annotated strikes"),
    (by_method, "C1", f"cut at {DEFAULT_METHOD}'s strikes"),
):
    mean, sd = curves.mean(axis=0), curves.std(axis=0, ddof=1)
    ax.fill_between(pct, mean - sd, mean + sd, color=colour, alpha=0.2)
    ax.plot(pct, mean, color=colour, label=f"{label} ({len(curves)} strides, mean +- SD)")
ax.set_xlabel("gait cycle (% from right heel strike)")
ax.set_ylabel("right knee flexion (deg, + flexed)")
ax.legend(fontsize=8)
fig.tight_layout()
show(fig)
shift = np.median(errors[(DEFAULT_METHOD, "annotation", "strikes")][0]) / 1000.0 / np.median(stride_s) * 100
print(
    f"median stride {np.median(stride_s):.3f} s; {DEFAULT_METHOD}'s median strike error = {shift:+.1f} % of the cycle"
)
mean_ann, mean_met = by_annotation.mean(axis=0), by_method.mean(axis=0)
realigned = np.interp(pct - shift, pct, mean_met, period=100.0)  # the cycle is periodic
rms_raw = float(np.sqrt(np.mean((mean_ann - mean_met) ** 2)))
rms_shifted = float(np.sqrt(np.mean((mean_ann - realigned) ** 2)))
print(f"RMS difference of the two mean cycles: {rms_raw:.2f} deg; after undoing the shift: {rms_shifted:.2f} deg")

# %% [markdown]
# ## What to remember

# %%
e_hs, n_hs = errors[(DEFAULT_METHOD, "annotation", "strikes")]
e_to, n_to = errors[(DEFAULT_METHOD, "annotation", "toe_offs")]
take_home(
    f"Angles: the shipped plug_in_gait_lower model reproduces Vicon's Plug-in-Gait sagittal angles on "
    f"this real walk to at most {max(sagittal):.2f} deg RMSE (frontal and transverse at most {max(others):.2f} deg).\n"
    f"Events ({DEFAULT_METHOD}, the default) against the annotation: heel strikes median {np.median(e_hs):+.1f} ms "
    f"(range {e_hs.min():+.0f} to {e_hs.max():+.0f} ms, {e_hs.size}/{n_hs} found), toe-offs median "
    f"{np.median(e_to):+.1f} ms (range {e_to.min():+.0f} to {e_to.max():+.0f} ms, {e_to.size}/{n_to}); "
    f"a strike offset of {shift:+.1f} % of the cycle. One subject, one walk: a check of the code, "
    "not a population estimate."
)
