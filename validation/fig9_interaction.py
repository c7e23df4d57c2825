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

Run ``python -m validation.fig9_interaction [out.png]``.
"""

from __future__ import annotations

__all__ = ["CASES", "compute", "compute_case", "plot"]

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


def plot(results: dict[str, dict], path=None):
    """Plot each case's estimates against the quasi-static filter (seed Fig. 9 style)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(results)
    cols = 2
    rows = (n + 1) // 2
    fig, axes = plt.subplots(rows, cols, figsize=(11, 3.6 * rows), squeeze=False)
    for ax, (label, d) in zip(axes.ravel(), results.items(), strict=False):
        f = d["frequency"]
        ax.semilogx(f, d["force"], "k-", label="force")
        ax.semilogx(f, d["rail"], "k--", label="rail vibration")
        ax.semilogx(f, d["wheel"], "k:", label="wheel vibration")
        ax.semilogx(f, d["quasi_static"], "k-.", label="quasi-static filter")
        ax.set(title=label, xlabel="frequency [Hz]", ylabel="contact filter [dB]")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig


if __name__ == "__main__":
    import sys

    res = compute()
    out = sys.argv[1] if len(sys.argv) > 1 else "fig9_interaction.png"
    plot(res, out)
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
    print(f"\nwrote {out}")
