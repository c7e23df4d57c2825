"""The filters layer's commands of ``contact-filters``: ``filter``, ``measured``, ``interaction``.

The application (:func:`reports.cli.main`) assembles the command line: each layer
registers the commands it owns on the application's sub-parsers, this one through
:func:`register`. Plotting belongs to the reports layer, so the commands here compute and
write CSV files and draw their PNG through callbacks the application passes in (none: no
PNG). Shared pieces for the other layers' commands: :func:`add_scene_arguments`,
:func:`scene_from_args`, :func:`model_list`, :func:`guarded`.

Sub-commands
------------
filter       one roughness profile (a measured file or a named shape) through chosen models
measured     several measured lines (one file per lateral position) through every model
interaction  time-domain wheel/rail interaction with the contact filter at every step
"""

from __future__ import annotations

import argparse
import functools
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np

from . import _validate as v
from . import measured
from ._cli import (
    OptionError,
    StagedOutput,
    check_input_file,
    guarded,
    in_range,
    integer,
    positive,
    real_list,
    run_guarded,
)
from ._io import scene_comment as _scene_comment
from ._io import write_csv as _write_csv
from .models import MODELS, info, names
from .scene import STEEL_E, STEEL_NU, Scene

__all__ = [
    "register",
    "add_scene_arguments",
    "scene_from_args",
    "model_list",
    "guarded",
    "run_guarded",
    "OptionError",
    "read_error",
]

#: Most samples of a generated profile (--length, --wavelength, --dx): about 100 MB of
#: model work arrays, a few seconds for the fast models.
MAX_GENERATED_SAMPLES = 2_000_000


def add_scene_arguments(p: argparse.ArgumentParser, *, default_load: float | None = 50e3) -> None:
    """Add the scene options (radii, E, nu, --load | --approach) to parser ``p``."""
    g = p.add_argument_group("scene (SI units)")
    g.add_argument(
        "--wheel-radius",
        type=positive("m"),
        default=0.46,
        metavar="M",
        help="wheel rolling radius R [m] > 0 (default 0.46)",
    )
    g.add_argument(
        "--rail-radius",
        type=positive("m"),
        default=0.46,
        metavar="M",
        help="rail transverse radius R_t [m] > 0 (default 0.46; equal radii: circular contact)",
    )
    g.add_argument(
        "--youngs-modulus",
        type=positive("Pa"),
        default=STEEL_E,
        metavar="PA",
        help="Young's modulus E [Pa] > 0 (default 210e9)",
    )
    g.add_argument(
        "--poisson-ratio",
        type=in_range(0.0, 0.5, closed=False),
        default=STEEL_NU,
        metavar="NU",
        help="Poisson's ratio, 0 < nu < 0.5 (default 0.3)",
    )
    m = g.add_mutually_exclusive_group()
    m.add_argument(
        "--load",
        type=positive("N"),
        metavar="N",
        help=f"nominal wheel load P0 [N] > 0 (default {default_load:g})",
    )
    m.add_argument(
        "--approach",
        type=positive("m"),
        metavar="M",
        help="nominal approach delta0 [m] > 0 instead of the load",
    )
    p.set_defaults(_default_load=default_load)


def scene_from_args(args: argparse.Namespace) -> Scene:
    """The :class:`Scene` of options added by :func:`add_scene_arguments`.

    A scene the options cannot make (e.g. a load whose Hertz contact is not small
    against the radii) raises :class:`OptionError` naming ``--load`` or ``--approach``.
    """
    kw = dict(
        wheel_radius=args.wheel_radius,
        rail_radius=args.rail_radius,
        youngs_modulus=args.youngs_modulus,
        poisson_ratio=args.poisson_ratio,
    )
    if args.approach is not None:
        kw["approach"], option = args.approach, "--approach"
    else:
        kw["load"] = args.load if args.load is not None else args._default_load
        option = "--load" if args.load is not None else f"--load (default {kw['load']:g} N)"
    try:
        return Scene(**kw)
    except ValueError as exc:
        raise OptionError(f"{option}: {exc}") from None


def model_list(text: str) -> list[str]:
    """argparse type of ``--models``: comma-separated registered model names, at least one,
    each once."""
    chosen = [t.strip() for t in text.split(",") if t.strip()]
    if not chosen:
        raise argparse.ArgumentTypeError(
            f"empty list of models; give one or more of {sorted(MODELS)}, comma-separated"
        )
    for n in chosen:
        try:
            info(n)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    twice = sorted({n for n in chosen if chosen.count(n) > 1})
    if twice:
        raise argparse.ArgumentTypeError(
            f"model(s) {twice} listed more than once (each model gives one column)"
        )
    return chosen


def read_error(option: str, path, exc: ValueError) -> OptionError:
    """An :class:`OptionError` for a file given by ``option`` that could not be read: the
    reader's message, with its parameter names written as the command's options."""
    msg = str(exc).replace("pass resample=True", "pass --resample")
    msg = msg.replace("distance_unit=", "--distance-unit ").replace(
        "displacement_unit=", "--displacement-unit "
    )
    name = str(path)
    if msg.startswith(name):
        msg = msg[len(name) :].lstrip(": ")
    return OptionError(f"{option} {name!r}: {msg}")


def _check_roughness(scene: Scene, r, options: str) -> None:
    """OptionError naming ``options`` when the roughness they made is not plausible."""
    try:
        v.roughness_scale(scene, np.asarray(r, dtype=float), name="r")
    except ValueError as exc:
        raise OptionError(f"{options}: {exc}") from None


def register(
    subparsers,
    *,
    plot_filter_effect: Callable | None = None,
    plot_measured: Callable | None = None,
    plot_interaction: Callable | None = None,
) -> None:
    """Add ``filter``, ``measured`` and ``interaction`` to the application's sub-parsers.

    Each command stores its handler as ``args._run`` (called with the parsed namespace,
    returns the exit code; errors reported as :func:`filters._cli.run_guarded` says).

    Parameters
    ----------
    subparsers
        The application's ``ArgumentParser.add_subparsers()`` action.
    plot_filter_effect : callable or None
        ``plot_filter_effect(path, runs, *, axis, title)``: the ``filter`` command's
        filter-effect PNG from its :class:`filters.analysis.ProfileRun` list.
    plot_measured : callable or None
        ``plot_measured(result, path, *, combined)``: the ``measured`` command's PNG of
        its :class:`filters.measured.MeasuredResult`.
    plot_interaction : callable or None
        ``plot_interaction(result, path, *, spectra)``: the ``interaction`` command's PNG.
        None for any of them: that command writes its CSV files only.
    """
    fast = names(fast=True)
    f = subparsers.add_parser(
        "filter",
        help="filter one roughness profile",
        description=(
            "Filter a roughness profile through contact models. Give a measured file "
            "(--profile, with its units) or a named shape (--shape). Writes "
            "<out>/profile_results.csv (x_c, q and F per model), <out>/filter_effect.csv "
            "(one-third-octave bands) and <out>/filter_effect.png, all at once when the "
            "command succeeds (nothing on an error)."
        ),
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=(
            "Examples:\n"
            "  contact-filters filter --shape cosine --wavelength 0.0129 --amplitude 25e-6\n"
            "  contact-filters filter --profile trolley.csv --distance-unit mm "
            "--displacement-unit um --speed 27.78 --axis frequency\n"
        ),
    )
    src = f.add_mutually_exclusive_group(required=True)
    src.add_argument("--profile", type=Path, help="measured profile file: distance, displacement")
    src.add_argument("--shape", choices=["cosine", "dipped", "random"], help="a named shape")
    f.add_argument(
        "--distance-unit",
        default=None,
        help="unit of the file's distance column (m, mm, um; default m) [--profile only]",
    )
    f.add_argument(
        "--displacement-unit",
        default=None,
        help="unit of the file's roughness column (m, mm, um) [required with --profile]",
    )
    f.add_argument(
        "--resample",
        action="store_true",
        help="resample a non-uniform or unsorted file linearly onto a uniform grid "
        "[--profile only]",
    )
    f.add_argument(
        "--wavelength",
        type=positive("m"),
        default=None,
        help="cosine wavelength [m] > 0 (default 3a) [--shape cosine]",
    )
    amp = f.add_mutually_exclusive_group()
    amp.add_argument(
        "--amplitude",
        type=positive("m"),
        default=None,
        help="cosine amplitude [m] > 0 (default 10e-6) [--shape cosine]",
    )
    amp.add_argument(
        "--curvature-ratio",
        type=positive(),
        default=None,
        help="cosine amplitude from a curvature ratio > 0 instead (README, Definitions) "
        "[--shape cosine]",
    )
    f.add_argument(
        "--depth",
        type=positive("m"),
        default=None,
        help="dipped joint depth h [m] > 0 (default 3e-3) [--shape dipped]",
    )
    f.add_argument(
        "--half-length",
        type=positive("m"),
        default=None,
        help="dipped joint half length l [m] > 0 (default 0.5) [--shape dipped]",
    )
    f.add_argument(
        "--spectrum",
        default=None,
        help="random roughness spectrum name (filters.roughness.SPECTRA; default "
        "wheel_cast_iron_block) [--shape random]",
    )
    f.add_argument(
        "--seed",
        type=integer(0),
        default=None,
        help="random seed >= 0 (default 1) [--shape random]",
    )
    f.add_argument(
        "--length",
        type=positive("m"),
        default=None,
        help="length of a generated profile [m] > 0 (default 1.2) [--shape cosine, random]",
    )
    f.add_argument(
        "--dx",
        type=positive("m"),
        default=None,
        help="sampling of a generated profile [m] > 0, at most a/10 [--shape]",
    )
    f.add_argument(
        "--models",
        type=model_list,
        default=list(fast),
        help=f"comma-separated models, each once (default {','.join(fast)})",
    )
    f.add_argument(
        "--axis",
        choices=["wavelength", "frequency", "f_nd"],
        default="wavelength",
        help="band variable of the filter effect",
    )
    f.add_argument(
        "--speed",
        type=positive("m/s"),
        default=None,
        help="train speed [m/s] > 0 for --axis frequency (default 100 km/h)",
    )
    f.add_argument(
        "--questions",
        choices=["both", "load", "approach"],
        default=None,
        help="equivalent roughness at constant load, blocked force at the nominal approach, "
        "or both (default both; load only for --shape dipped, whose plateau r = h is not "
        "the undisturbed rail level the blocked force needs)",
    )
    f.add_argument("--out", type=Path, default=Path("out/filter"), help="output folder")
    add_scene_arguments(f)
    f.set_defaults(_run=guarded(functools.partial(_cmd_filter, plot=plot_filter_effect)))
    _add_measured(subparsers, plot_measured)
    from .interaction import cli as interaction_cli

    i = subparsers.add_parser(
        "interaction",
        help="time-domain wheel/rail interaction (see interaction --help)",
        description=interaction_cli.DESCRIPTION,
    )
    interaction_cli.add_arguments(i)
    i.set_defaults(_run=guarded(functools.partial(interaction_cli.run, plot=plot_interaction)))


#: The filter command's shape options: the sources they apply to, and their defaults.
_SHAPE_OPTIONS = {
    "wavelength": (("cosine",), None),
    "amplitude": (("cosine",), None),
    "curvature_ratio": (("cosine",), None),
    "depth": (("dipped",), 3e-3),
    "half_length": (("dipped",), 0.5),
    "spectrum": (("random",), "wheel_cast_iron_block"),
    "seed": (("random",), 1),
    "length": (("cosine", "random"), 1.2),
    "dx": (("cosine", "dipped", "random"), None),
    "distance_unit": (("profile",), "m"),
    "displacement_unit": (("profile",), None),
    "resample": (("profile",), False),
}


def _check_filter_options(args: argparse.Namespace) -> None:
    """Refuse options that do not apply to the chosen source (they would be ignored);
    fill in the defaults of those that do."""
    source = "profile" if args.profile is not None else args.shape
    for dest, (applies, default) in _SHAPE_OPTIONS.items():
        given = getattr(args, dest)
        if given is not None and given is not False and source not in applies:
            where = " or ".join("--profile" if a == "profile" else f"--shape {a}" for a in applies)
            raise OptionError(
                f"--{dest.replace('_', '-')} applies to {where} only, not to "
                f"{'--profile' if source == 'profile' else f'--shape {source}'}"
            )
        if given is None:
            setattr(args, dest, default)
    if args.speed is not None and args.axis != "frequency":
        raise OptionError("--speed applies to --axis frequency only (the band variable)")
    if args.speed is None:
        args.speed = 100 / 3.6
    if source == "profile" and args.displacement_unit is None:
        raise OptionError(
            "--displacement-unit is required with --profile (the unit of the roughness "
            "column: m, mm or um)"
        )
    if source == "random":
        from .roughness import SPECTRA

        if args.spectrum not in SPECTRA:
            raise OptionError(f"--spectrum must be one of {list(SPECTRA)}, got {args.spectrum!r}")


def _generated_grid(scene: Scene, dx: float, length: float, what: str) -> None:
    """Check a generated profile's sampling and size (OptionError naming ``what``)."""
    a = scene.semi_length
    if dx > 2 * a / v.MIN_SAMPLES_PER_CONTACT:
        raise OptionError(
            f"--dx = {dx:g} m gives {2 * a / dx:.1f} samples per contact length 2a = "
            f"{2 * a:.4g} m; at least {v.MIN_SAMPLES_PER_CONTACT} are needed "
            f"(--dx <= {2 * a / v.MIN_SAMPLES_PER_CONTACT:.4g} m)"
        )
    n = length / dx
    if n > MAX_GENERATED_SAMPLES:
        raise OptionError(
            f"{what} = {length:.4g} m sampled at dx = {dx:.4g} m gives {n:.3g} samples, more "
            f"than {MAX_GENERATED_SAMPLES:.0e}: a shorter profile or a coarser --dx"
        )
    needed = 6 * a + 16 * dx  # run_profile: a margin of 3a at each end, >= 16 positions
    if length < needed:
        raise OptionError(
            f"{what} = {length:.4g} m is too short for the contact: at least {needed:.4g} m "
            "(3a at each end and 16 wheel positions)"
        )


def _check_measured_grid(scene: Scene, x: np.ndarray, what: str) -> None:
    """OptionError naming ``what`` when a read profile is too coarse or too short."""
    a, dx = scene.semi_length, float(x[1] - x[0])
    if dx > 2 * a / v.MIN_SAMPLES_PER_CONTACT:
        raise OptionError(
            f"{what}: its spacing dx = {dx:.4g} m gives {2 * a / dx:.1f} samples per contact "
            f"length 2a = {2 * a:.4g} m; at least {v.MIN_SAMPLES_PER_CONTACT} are needed "
            "(check --distance-unit)"
        )
    needed = 6 * a + 16 * dx
    if x[-1] - x[0] < needed:
        raise OptionError(
            f"{what}: {x[-1] - x[0]:.4g} m long, too short for the contact: at least "
            f"{needed:.4g} m (3a at each end and 16 wheel positions; check --distance-unit)"
        )


def _profile_from_args(
    args: argparse.Namespace, scene: Scene
) -> tuple[np.ndarray, np.ndarray, str]:
    from . import roughness

    if args.profile is not None:
        path = check_input_file("--profile", args.profile)
        try:
            x, r = roughness.read_profile(
                path,
                distance_unit=args.distance_unit,
                displacement_unit=args.displacement_unit,
                resample=args.resample,
            )
        except ValueError as exc:
            raise read_error("--profile", path, exc) from None
        _check_roughness(scene, r, f"--profile {str(path)!r} (--displacement-unit)")
        _check_measured_grid(scene, x, f"--profile {str(path)!r}")
        return x, r, f"measured profile {args.profile}"
    a = scene.semi_length
    if args.shape == "cosine":
        lam = args.wavelength if args.wavelength is not None else 3 * a
        if args.dx is not None and lam < 4 * args.dx:
            raise OptionError(
                f"--wavelength = {lam:g} m is shorter than 4 samples of --dx = {args.dx:g} m"
            )
        dx = args.dx or min(lam / 32, 2 * a / 160)
        length = max(args.length, 20 * lam + 12 * a)
        _generated_grid(scene, dx, length, "--wavelength/--length: the cosine's length")
        n = int(np.ceil(length / dx))
        x = np.arange(n + 1) * dx - 0.5 * n * dx
        if args.curvature_ratio is not None:
            r = roughness.cosine(
                x,
                wavelength=lam,
                curvature_ratio=args.curvature_ratio,
                wheel_radius=scene.wheel_radius,
            )
            _check_roughness(scene, r, "--curvature-ratio with --wavelength")
        else:
            amplitude = args.amplitude if args.amplitude is not None else 10e-6
            _check_roughness(scene, [amplitude], "--amplitude")
            r = roughness.cosine(x, wavelength=lam, amplitude=amplitude)
        return x, r, f"cosine lambda={lam:.6g} m"
    if args.shape == "dipped":
        _check_roughness(scene, [args.depth], "--depth")
        dx = args.dx or 2 * a / 160
        half = args.half_length + 12 * a
        _generated_grid(scene, dx, 2 * half, "--half-length: the profile's length")
        n = int(np.ceil(half / dx))
        x = np.arange(-n, n + 1) * dx
        r = roughness.dipped_joint(x, depth=args.depth, half_length=args.half_length)
        return x, r, f"dipped joint h={args.depth} m, l={args.half_length} m"
    dx = args.dx or 2 * a / 160
    _generated_grid(scene, dx, args.length, "--length")
    n = int(np.ceil(args.length / dx))
    x = np.arange(n + 1) * dx
    r = roughness.random_from_spectrum(x, spectrum=args.spectrum, seed=args.seed)
    return x, r, f"random roughness, spectrum {args.spectrum}, seed {args.seed}"


def _cmd_filter(args: argparse.Namespace, *, plot=None) -> int:
    from . import analysis

    _check_filter_options(args)
    with StagedOutput("--out", args.out) as staged:
        scene = scene_from_args(args)
        x, r, label = _profile_from_args(args, scene)
        print(
            f"contact-filters: {label}: {x.size} samples, dx = {x[1] - x[0]:.4g} m; "
            f"models {', '.join(args.models)}",
            file=sys.stderr,
        )
        choice = args.questions or ("load" if args.shape == "dipped" else "both")
        questions = ("load", "approach") if choice == "both" else (choice,)
        if args.questions is None and args.shape == "dipped":
            print(
                "contact-filters: dipped joint: equivalent roughness at constant load only "
                "(the blocked force needs r measured from the undisturbed rail level; F "
                "columns are empty); pass --questions to override",
                file=sys.stderr,
            )
        runs = []
        for name in _progress(args.models, desc="models"):
            runs += analysis.run_profile(
                scene, x, r, models=[name], axis=args.axis, speed=args.speed, questions=questions
            )
        out: Path = staged.dir
        axis_col = {"wavelength": "wavelength_m", "frequency": "frequency_Hz", "f_nd": "f_nd"}[
            args.axis
        ]
        comments = [
            label,
            _scene_comment(scene),
            "q: equivalent roughness at constant load, "
            "q = delta0 - delta (positive on an asperity); F: blocked force at delta0",
        ]
        _write_csv(
            out / "profile_results.csv",
            ["x_c_m", "r_m"]
            + [h for run in runs for h in (f"q_{run.model}_m", f"F_{run.model}_N")],
            [runs[0].positions, np.interp(runs[0].positions, x, r)]
            + [c for run in runs for c in (run.equivalent_roughness, run.blocked_force)],
            comments,
        )
        _write_csv(
            out / "filter_effect.csv",
            [axis_col] + [f"filter_effect_{run.model}_dB" for run in runs],
            [runs[0].band_centres] + [run.filter_effect for run in runs],
            comments
            + ["filter effect: band level of q minus band level of r (one-third octaves, base 10)"],
        )
        if plot is not None:
            plot(out / "filter_effect.png", runs, axis=args.axis, title=label)
    for run in runs:
        print(
            f"  {run.model:10s} {run.positions.size} positions in {run.seconds:.3g} s",
            file=sys.stderr,
        )
    png = ", filter_effect.png" if plot is not None else ""
    print(
        f"contact-filters: wrote {args.out}/profile_results.csv, filter_effect.csv{png}",
        file=sys.stderr,
    )
    return 0


def _progress(iterable, **kw):
    from tqdm import tqdm

    return tqdm(iterable, file=sys.stderr, leave=False, **kw)


def _add_measured(sub, plot) -> None:
    p = sub.add_parser(
        "measured",
        help="several measured line files through every model (see measured --help)",
        description=(
            "Run the contact models on measured roughness lines (one file per lateral "
            "position) and write one-third-octave levels, filter effects and a plot against "
            "the EN ISO 3095 limit. Optionally combine with rail roughness."
        ),
        epilog=(
            "Example: %(prog)s line_m8.txt line_0.txt line_p8.txt --lateral=-8,0,8 "
            "--lateral-unit mm --distance-unit mm --displacement-unit um --speed-kmh 100 "
            "--out results/"
        ),
    )
    p.add_argument(
        "files",
        nargs="+",
        metavar="FILE",
        help="measured wheel (or rail) roughness lines, "
        "distance vs displacement, one file per lateral position",
    )
    p.add_argument(
        "--lateral",
        type=real_list,
        default=None,
        help="lateral position of each file (comma list, wheel centre = 0, increasing); "
        "required for more than one file",
    )
    p.add_argument(
        "--lateral-unit", default="mm", choices=("m", "mm"), help="unit of --lateral (default mm)"
    )
    p.add_argument("--distance-unit", required=True, help="distance unit of the files (m, mm)")
    p.add_argument(
        "--displacement-unit", required=True, help="displacement unit of the files (m, mm, um)"
    )
    p.add_argument(
        "--resample",
        action="store_true",
        help="resample lines onto a common uniform grid (their overlap)",
    )
    p.add_argument(
        "--rail",
        nargs="+",
        default=None,
        metavar="FILE",
        help="rail roughness line file(s) to combine with the wheel (same units)",
    )
    p.add_argument(
        "--rail-lateral",
        type=real_list,
        default=None,
        help="lateral positions of the --rail files (as --lateral)",
    )
    add_scene_arguments(p, default_load=50e3)
    p.add_argument(
        "--models",
        type=model_list,
        default=list(measured.DEFAULT_MODELS),
        help=f"comma list of models, each once (default {','.join(measured.DEFAULT_MODELS)})",
    )
    p.add_argument(
        "--speed-kmh",
        type=positive("km/h"),
        default=None,
        help="train speed [km/h] > 0: bands centred in frequency f = V/wavelength "
        "instead of wavelength (the table keeps a wavelength column)",
    )
    p.add_argument(
        "--margin",
        type=positive("m"),
        default=None,
        metavar="M",
        help="skip this length at each profile end [m] > 0 (default 4 a)",
    )
    p.add_argument(
        "--boussinesq-step",
        type=integer(1),
        default=4,
        help="evaluate Boussinesq every N >= 1 positions (default 4)",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=Path("measured_out"),
        help="output folder (default measured_out)",
    )
    p.set_defaults(_run=guarded(functools.partial(_cmd_measured, plot=plot)))


def _lateral_positions(scene: Scene, files, lateral, unit: str, option: str) -> np.ndarray:
    """The lateral positions [m] of ``files`` from ``option`` (in ``unit``), checked."""
    if lateral is None:
        if len(files) > 1:
            raise OptionError(f"{option} is required with more than one file ({len(files)})")
        return np.array([0.0])
    if len(lateral) != len(files):
        raise OptionError(
            f"{option} gives {len(lateral)} positions for {len(files)} files (one per file)"
        )
    scale = 1e-3 if unit == "mm" else 1.0
    y = np.asarray(lateral, dtype=float) * scale
    if y.size > 1 and not np.all(np.diff(y) > 0):
        raise OptionError(f"{option} must be strictly increasing, got {lateral}")
    bound = v.lateral_bound(scene)
    far = float(np.max(np.abs(y)))
    if far > bound:
        hint = (
            "; are they in mm? pass --lateral-unit mm"
            if unit == "m" and far * 1e-3 <= bound
            else ""
        )
        raise OptionError(
            f"{option}: |y| = {far:.4g} m is beyond the plausible +-{bound:.3g} m of the "
            f"wheel centre (the rail crown of radius {scene.rail_radius:g} m falls away from "
            f"the wheel by more than any roughness there){hint}"
        )
    return y


def _cmd_measured(args: argparse.Namespace, *, plot=None) -> int:
    """``measured``: writes ``<out>/measured_bands.csv`` (and ``measured_bands.png``)."""
    from .measured import combine_levels, combine_profiles, run_models, write_csv
    from .roughness import read_profiles

    scene = scene_from_args(args)
    files = [check_input_file("FILE", f) for f in args.files]
    rails = [check_input_file("--rail", f) for f in args.rail or []]
    y_wheel = _lateral_positions(scene, files, args.lateral, args.lateral_unit, "--lateral")
    y_rail = None
    if rails:
        y_rail = _lateral_positions(
            scene, rails, args.rail_lateral, args.lateral_unit, "--rail-lateral"
        )
    elif args.rail_lateral is not None:
        raise OptionError("--rail-lateral applies to --rail files only")

    def read(paths, y, option):
        try:
            x, r = read_profiles(
                paths,
                lateral=y,
                distance_unit=args.distance_unit,
                displacement_unit=args.displacement_unit,
                resample=args.resample,
            )
        except ValueError as exc:
            bad = next((p for p in paths if str(exc).startswith(str(p))), paths[0])
            raise read_error(option, bad, exc) from None
        _check_roughness(scene, r, f"{option} (--displacement-unit)")
        return x, (r[:, 0] if r.shape[1] == 1 else r), (None if r.shape[1] == 1 else y)

    with StagedOutput("--out", args.out) as staged:
        x, r, y = read(files, y_wheel, "FILE")
        speed = None if args.speed_kmh is None else args.speed_kmh / 3.6
        res = run_models(
            scene,
            x,
            r,
            lateral=y,
            models=args.models,
            speed=speed,
            margin=args.margin,
            boussinesq_step=args.boussinesq_step,
            progress=True,
        )
        extra, combined = {}, None
        if rails:
            xr, rr, yr = read(rails, y_rail, "--rail")
            rail = run_models(scene, xr, rr, lateral=yr, models=[], speed=speed, margin=args.margin)
            if rail.centres.size == res.centres.size and np.allclose(rail.centres, res.centres):
                combined = combine_levels(res.input_level, rail.input_level)
            else:
                common, iw, ir = np.intersect1d(
                    np.round(res.centres, 12), np.round(rail.centres, 12), return_indices=True
                )
                combined = np.full(res.centres.size, np.nan)
                combined[iw] = combine_levels(res.input_level[iw], rail.input_level[ir])
            extra["rail_level_dB_re_1um"] = np.interp(
                res.centres, rail.centres, rail.input_level, left=np.nan, right=np.nan
            )
            extra["combined_energy_sum_dB_re_1um"] = combined
            try:
                xs, rs = combine_profiles(x, r, xr, rr)
            except ValueError as exc:
                print(f"note: no sample-by-sample sum ({exc})", file=sys.stderr)
            else:
                lines = rs if rs.ndim == 2 else rs[:, None]
                summed = run_models(
                    scene,
                    xs,
                    rs if lines.shape[1] > 1 else lines[:, 0],
                    lateral=y if lines.shape[1] > 1 else None,
                    models=[],
                    speed=speed,
                    margin=args.margin,
                )
                extra["combined_profile_sum_dB_re_1um"] = np.interp(
                    res.centres, summed.centres, summed.input_level, left=np.nan, right=np.nan
                )
        staged_csv = write_csv(
            res,
            staged.dir / "measured_bands.csv",
            extra=extra,
            header=[
                f"files: {' '.join(args.files)}",
                f"rail: {' '.join(args.rail) if args.rail else 'none'}",
            ],
        )
        if plot is not None:
            plot(res, staged.dir / "measured_bands.png", combined=combined)
    path = staged.final(staged_csv)
    png = args.out / "measured_bands.png"
    print(f"wrote {path}" + (f" and {png}" if plot is not None else ""))
    return 0
