"""Fig. 9 analogue: the contact filter estimated from the time-domain interaction model.

Seed section 5.3: the interaction model is run (a) with the roughness filtered by the
quasi-static 2-D mattress and a Hertz spring, and (b) with the raw roughness and the
mattress evaluated at every time step, both with loss of contact. The dynamic estimate
of the contact filter is the band-level difference (b) - (a) of the contact force, the
rail or the wheel displacement, plus the quasi-static filter effect L_q - L_r (the
difference of the inputs of the two runs); it is plotted against the quasi-static
filter effect itself.

Cases: block-braked wheel roughness at 100 km/h, 25 kN (seed Fig. 9a); corrugated rail
(CNOSSOS average-network rail spectrum + 50 mm corrugation at 25 dB re 1 um, ours) at
140 km/h, 25 kN (Fig. 9b); the dipped joint of Eq. 16 at 25 and 50 kN, 50 and 100 km/h.

The results are stored under ``validation/reference/fig9_interaction/`` through the data
layer (:func:`validation.store.write`: one table ``case<i>.csv`` per case, full precision,
with a sidecar of label, parameters, statistics, provenance, checksum and the hash of
:data:`SOURCES`, so :func:`status` tells results made before the interaction model
changed). The report draws them (:func:`reports.figures.plot_fig9`).

Run ``python -m validation.fig9_interaction`` to recompute and store.
"""

from __future__ import annotations

import re
import time
from pathlib import Path

from . import store as _store

__all__ = [
    "CASES",
    "DIRECTORY",
    "SOURCES",
    "COMMAND",
    "compute",
    "compute_case",
    "store",
    "load",
    "status",
]

#: Where the stored results live.
DIRECTORY = _store.REFERENCE_DIR / "fig9_interaction"
#: Sources the results depend on (a change makes them "outdated"): this module and every
#: filter (the interaction model uses the mattress, Hertz, bands and roughness modules).
SOURCES = ("validation/fig9_interaction.py", "filters/**/*.py")
#: The command that regenerates them.
COMMAND = "python -m validation.fig9_interaction"
#: Stored curves: result key -> column name.
_CURVES = {
    "frequency": "frequency_Hz",
    "quasi_static": "quasi_static_dB",
    "force": "force_dB",
    "rail": "rail_dB",
    "wheel": "wheel_dB",
}

#: (label, case name, speed [m/s], load [N])
CASES: tuple[tuple[str, str, float, float], ...] = (
    ("block-braked wheel, 100 km/h, 25 kN", "block_braked", 100 / 3.6, 25e3),
    ("corrugated rail, 140 km/h, 25 kN", "corrugated", 140 / 3.6, 25e3),
    ("dipped joint, 50 km/h, 25 kN", "dipped_joint", 50 / 3.6, 25e3),
    ("dipped joint, 100 km/h, 25 kN", "dipped_joint", 100 / 3.6, 25e3),
    ("dipped joint, 50 km/h, 50 kN", "dipped_joint", 50 / 3.6, 50e3),
    ("dipped joint, 100 km/h, 50 kN", "dipped_joint", 100 / 3.6, 50e3),
)


def compute_case(
    name: str,
    *,
    speed: float,
    load: float,
    duration: float = 1.0,
    sample_rate: float = 40e3,
    dx: float = 2e-4,
    seed: int = 1,
) -> dict:
    """Dynamic and quasi-static contact-filter estimates of one case (dB per band).

    Parameters
    ----------
    name : str
        Case name of :func:`filters.interaction.case_profile`.
    speed : float
        Train speed [m/s], > 0.
    load : float
        Static load [N], > 0.
    duration : float
        Running time of the random cases [s], > 0 (the dipped joint runs its 4 m).
    sample_rate : float
        1 / dt [Hz].
    dx : float
        Roughness grid spacing [m].
    seed : int
        Seed of the random roughness.

    Returns
    -------
    dict
        ``frequency`` [Hz]; ``quasi_static``, ``force``, ``rail``, ``wheel`` [dB]
        (estimates of the filter effect); ``loss_of_contact_a``/``_b`` (fractions of
        samples); ``max_force_a``/``_b`` [N]; ``wall_a``/``wall_b`` [s].
    """
    from filters import Scene, bands
    from filters.interaction import InteractionOptions, band_spectra, case_profile, simulate

    c = case_profile(name, duration=duration + 0.02, dx=dx, seed=seed, speed=speed, load=load)
    scene = Scene(load=c.load)
    run_for = None if name == "dipped_joint" else duration
    opts = dict(sample_rate=sample_rate, duration=run_for)
    a = InteractionOptions(contact="hertz", prefilter="mattress", **opts)
    ra = simulate(scene, c.x, c.r, speed=c.speed, options=a)
    rb = simulate(scene, c.x, c.r, speed=c.speed, options=InteractionOptions(**opts))
    sa, sb = band_spectra(ra), band_spectra(rb)
    _, qs = bands.filter_effect(
        c.x,
        c.r,
        ra.input_roughness,
        positions=ra.input_position,
        axis="frequency",
        speed=c.speed,
        centres=sa.frequency,
        method="periodic",
        dynamic_range=None,
    )
    return {
        "frequency": sa.frequency,
        "quasi_static": qs,
        "force": sb.force - sa.force + qs,
        "rail": sb.rail - sa.rail + qs,
        "wheel": sb.wheel - sa.wheel + qs,
        "loss_of_contact_a": ra.loss_of_contact,
        "loss_of_contact_b": rb.loss_of_contact,
        "max_force_a": float(ra.contact_force.max()),
        "max_force_b": float(rb.contact_force.max()),
        "wall_a": ra.wall_time,
        "wall_b": rb.wall_time,
    }


def compute(
    *,
    cases=CASES,
    duration: float = 1.0,
    sample_rate: float = 40e3,
    dx: float = 2e-4,
    seed: int = 1,
) -> dict[str, dict]:
    """All cases of the Fig. 9 analogue: {label: :func:`compute_case` result}."""
    return {
        label: compute_case(
            name, speed=v, load=p, duration=duration, sample_rate=sample_rate, dx=dx, seed=seed
        )
        for label, name, v, p in cases
    }


def store(
    results: dict[str, dict], *, wall_time_s: float, directory: Path = DIRECTORY
) -> list[Path]:
    """Store :func:`compute` results, one table ``case<i>.csv`` per case in the order
    given, with its sidecar (:func:`validation.store.write`); returns the CSV paths.
    Tables of an earlier, longer run beyond these are removed."""
    directory = Path(directory)
    written = []
    for i, (label, d) in enumerate(results.items()):
        case = next((c for c in CASES if c[0] == label), None)
        written.append(
            _store.write(
                f"case{i}",
                {col: d[key] for key, col in _CURVES.items()},
                description=f"Fig. 9 analogue: {label}",
                parameters={
                    "label": label,
                    "case": case[1] if case else None,
                    "speed_m_s": case[2] if case else None,
                    "load_N": case[3] if case else None,
                    "compute_defaults": "validation.fig9_interaction.compute()",
                },
                statistics={k: float(v) for k, v in d.items() if k not in _CURVES},
                wall_time_s=wall_time_s / max(len(results), 1),
                directory=directory,
                sources=SOURCES,
            )
        )
    for old in _stems(directory)[len(results) :]:
        for suffix in (".csv", ".json"):
            (directory / f"{old}{suffix}").unlink(missing_ok=True)
    return written


def _stems(directory: Path) -> list[str]:
    """``case<i>`` stems stored in ``directory``, in order of i."""
    found = [p.stem for p in Path(directory).glob("case*.json") if re.fullmatch(r"case\d+", p.stem)]
    return sorted(found, key=lambda stem: int(stem[4:]))


def load(directory: Path = DIRECTORY) -> dict[str, dict]:
    """Read results stored by :func:`store` back in the form :func:`compute` returns."""
    stems = _stems(directory)
    if not stems:
        raise _store.ReferenceDataError(f"no Fig. 9 analogue results in {directory}: run {COMMAND}")
    out = {}
    for stem in stems:
        cols, meta = _store.read(stem, directory=Path(directory), hint=COMMAND)
        out[meta["parameters"]["label"]] = {
            **{key: cols[col] for key, col in _CURVES.items()},
            **meta.get("statistics", {}),
        }
    return out


def status(directory: Path = DIRECTORY) -> str:
    """``"ok"``, ``"missing"``, ``"stale"`` (a file does not match its checksum) or
    ``"outdated"`` (:data:`SOURCES` changed since the results were stored)."""
    found = {_store.status(stem, directory=directory) for stem in _stems(directory)}
    for state in ("missing", "stale", "outdated"):
        if state in found or (state == "missing" and not found):
            return state
    return "ok"


if __name__ == "__main__":
    t0 = time.perf_counter()
    res = compute()
    for path in store(res, wall_time_s=time.perf_counter() - t0):
        print(f"wrote {path}")
    for label, d in res.items():
        print(
            f"\n{label}: loss of contact (a) {100 * d['loss_of_contact_a']:.2f} %, "
            f"(b) {100 * d['loss_of_contact_b']:.2f} %; max force (a) "
            f"{d['max_force_a'] / 1e3:.1f} kN, (b) {d['max_force_b'] / 1e3:.1f} kN"
        )
        print("  f [Hz]   quasi-static  force   rail   wheel   [dB]")
        for i, f in enumerate(d["frequency"]):
            print(
                f"  {f:7.0f}  {d['quasi_static'][i]:10.1f}  {d['force'][i]:6.1f} "
                f"{d['rail'][i]:6.1f} {d['wheel'][i]:6.1f}"
            )
    print("\nthe figure is drawn by 'contact-filters report' (section: Fig. 9 analogue)")
