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

from . import measured
from ._io import scene_comment as _scene_comment
from ._io import write_csv as _write_csv
from .models import info, names
from .scene import STEEL_E, STEEL_NU, Scene

__all__ = [
    "register",
    "add_scene_arguments",
    "scene_from_args",
    "model_list",
    "guarded",
]


def guarded(handler: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
    """``handler`` with bad values reported as ``contact-filters: error: ...``, exit code 2.

    ValueError and TypeError (a bad scene value, an unknown model, ...) become one line on
    stderr instead of a traceback.
    """

    @functools.wraps(handler)
    def run(args: argparse.Namespace) -> int:
        try:
            return handler(args)
        except (ValueError, TypeError) as exc:
            print(f"contact-filters: error: {exc}", file=sys.stderr)
            return 2

    return run


def add_scene_arguments(p: argparse.ArgumentParser, *, default_load: float | None = 50e3) -> None:
    """Add the scene options (radii, E, nu, --load | --approach) to parser ``p``."""
    g = p.add_argument_group("scene (SI units)")
    g.add_argument(
        "--wheel-radius",
        type=float,
        default=0.46,
        metavar="M",
        help="wheel rolling radius R [m] (default 0.46)",
    )
    g.add_argument(
        "--rail-radius",
        type=float,
        default=0.46,
        metavar="M",
        help="rail transverse radius R_t [m] (default 0.46; equal radii: circular contact)",
    )
    g.add_argument(
        "--youngs-modulus",
        type=float,
        default=STEEL_E,
        metavar="PA",
        help="Young's modulus E [Pa] (default 210e9)",
    )
    g.add_argument(
        "--poisson-ratio",
        type=float,
        default=STEEL_NU,
        metavar="NU",
        help="Poisson's ratio (default 0.3)",
    )
    m = g.add_mutually_exclusive_group()
    m.add_argument(
        "--load",
        type=float,
        metavar="N",
        help=f"nominal wheel load P0 [N] (default {default_load:g})",
    )
    m.add_argument(
        "--approach",
        type=float,
        metavar="M",
        help="nominal approach delta0 [m] instead of the load",
    )
    p.set_defaults(_default_load=default_load)


def scene_from_args(args: argparse.Namespace) -> Scene:
    """The :class:`Scene` of options added by :func:`add_scene_arguments`."""
    kw = dict(
        wheel_radius=args.wheel_radius,
        rail_radius=args.rail_radius,
        youngs_modulus=args.youngs_modulus,
        poisson_ratio=args.poisson_ratio,
    )
    if args.approach is not None:
        return Scene(**kw, approach=args.approach)
    return Scene(**kw, load=args.load if args.load is not None else args._default_load)


def model_list(text: str) -> list[str]:
    """argparse type of ``--models``: comma-separated registered model names."""
    chosen = [t.strip() for t in text.split(",") if t.strip()]
    for n in chosen:
        try:
            info(n)
        except ValueError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    return chosen


def register(
    subparsers,
    *,
    plot_filter_effect: Callable | None = None,
    plot_measured: Callable | None = None,
    plot_interaction: Callable | None = None,
) -> None:
    """Add ``filter``, ``measured`` and ``interaction`` to the application's sub-parsers.

    Each command stores its handler as ``args._run`` (called with the parsed namespace,
    returns the exit code).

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
            "(one-third-octave bands) and <out>/filter_effect.png."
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
        default="m",
        help="unit of the file's distance column (m, mm, um) [required with --profile]",
    )
    f.add_argument(
        "--displacement-unit",
        default=None,
        help="unit of the file's roughness column (m, mm, um) [required with --profile]",
    )
    f.add_argument("--wavelength", type=float, default=None, help="cosine wavelength [m]")
    f.add_argument("--amplitude", type=float, default=None, help="cosine amplitude [m]")
    f.add_argument(
        "--curvature-ratio",
        type=float,
        default=None,
        help="cosine amplitude from a curvature ratio instead (README, Definitions)",
    )
    f.add_argument("--depth", type=float, default=3e-3, help="dipped joint depth h [m]")
    f.add_argument("--half-length", type=float, default=0.5, help="dipped joint half length l [m]")
    f.add_argument(
        "--spectrum",
        default="wheel_cast_iron_block",
        help="random roughness spectrum name (see filters.roughness.SPECTRA)",
    )
    f.add_argument("--seed", type=int, default=1, help="random seed")
    f.add_argument("--length", type=float, default=1.2, help="length of a generated profile [m]")
    f.add_argument("--dx", type=float, default=None, help="sampling of a generated profile [m]")
    f.add_argument(
        "--models",
        type=model_list,
        default=list(fast),
        help=f"comma-separated models (default {','.join(fast)})",
    )
    f.add_argument(
        "--axis",
        choices=["wavelength", "frequency", "f_nd"],
        default="wavelength",
        help="band variable of the filter effect",
    )
    f.add_argument(
        "--speed",
        type=float,
        default=100 / 3.6,
        help="train speed [m/s] for --axis frequency (default 100 km/h)",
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
    i.set_defaults(_run=functools.partial(interaction_cli.run, plot=plot_interaction))


def _profile_from_args(
    args: argparse.Namespace, scene: Scene
) -> tuple[np.ndarray, np.ndarray, str]:
    from . import roughness

    if args.profile is not None:
        if args.displacement_unit is None:
            raise SystemExit(
                "contact-filters: --displacement-unit is required with --profile "
                "(the unit of the roughness column: m, mm or um)"
            )
        x, r = roughness.read_profile(
            args.profile, distance_unit=args.distance_unit, displacement_unit=args.displacement_unit
        )
        return x, r, f"measured profile {args.profile}"
    a = scene.semi_length
    if args.shape == "cosine":
        lam = args.wavelength if args.wavelength is not None else 3 * a
        dx = args.dx or min(lam / 32, 2 * a / 160)
        n = int(np.ceil(max(args.length, 20 * lam + 12 * a) / dx))
        x = np.arange(n + 1) * dx - 0.5 * n * dx
        if args.curvature_ratio is not None:
            r = roughness.cosine(
                x,
                wavelength=lam,
                curvature_ratio=args.curvature_ratio,
                wheel_radius=scene.wheel_radius,
            )
        else:
            r = roughness.cosine(
                x, wavelength=lam, amplitude=args.amplitude if args.amplitude is not None else 10e-6
            )
        return x, r, f"cosine lambda={lam:.6g} m"
    if args.shape == "dipped":
        dx = args.dx or 2 * a / 160
        half = args.half_length + 12 * a
        n = int(np.ceil(half / dx))
        x = np.arange(-n, n + 1) * dx
        r = roughness.dipped_joint(x, depth=args.depth, half_length=args.half_length)
        return x, r, f"dipped joint h={args.depth} m, l={args.half_length} m"
    dx = args.dx or 2 * a / 160
    n = int(np.ceil(args.length / dx))
    x = np.arange(n + 1) * dx
    r = roughness.random_from_spectrum(x, spectrum=args.spectrum, seed=args.seed)
    return x, r, f"random roughness, spectrum {args.spectrum}, seed {args.seed}"


def _cmd_filter(args: argparse.Namespace, *, plot=None) -> int:
    from . import analysis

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
            "contact-filters: dipped joint: equivalent roughness at constant load only (the "
            "blocked force needs r measured from the undisturbed rail level; F columns are "
            "empty); pass --questions to override",
            file=sys.stderr,
        )
    runs = []
    for name in _progress(args.models, desc="models"):
        runs += analysis.run_profile(
            scene, x, r, models=[name], axis=args.axis, speed=args.speed, questions=questions
        )
    out: Path = args.out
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
        ["x_c_m", "r_m"] + [h for run in runs for h in (f"q_{run.model}_m", f"F_{run.model}_N")],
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
        f"contact-filters: wrote {out}/profile_results.csv, filter_effect.csv{png}", file=sys.stderr
    )
    return 0


def _progress(iterable, **kw):
    from tqdm import tqdm

    return tqdm(iterable, file=sys.stderr, leave=False, **kw)


def _floats(text: str) -> list[float]:
    try:
        return [float(t) for t in text.replace(";", ",").split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers, got {text!r}"
        ) from None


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
        help="measured wheel (or rail) roughness lines, "
        "distance vs displacement, one file per lateral position",
    )
    p.add_argument(
        "--lateral",
        type=_floats,
        default=None,
        help="lateral position of each file (comma list, wheel centre = 0); "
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
        type=_floats,
        default=None,
        help="lateral positions of the --rail files (as --lateral)",
    )
    g = p.add_argument_group("scene (SI units)")
    g.add_argument("--wheel-radius", type=float, default=0.46, help="wheel radius R [m]")
    g.add_argument("--rail-radius", type=float, default=0.46, help="rail transverse radius [m]")
    g.add_argument("--youngs-modulus", type=float, default=STEEL_E, help="E [Pa]")
    g.add_argument("--poisson-ratio", type=float, default=STEEL_NU, help="nu")
    m = g.add_mutually_exclusive_group()
    m.add_argument("--load", type=float, default=None, help="nominal load P0 [N] (default 50e3)")
    m.add_argument("--approach", type=float, default=None, help="nominal approach [m]")
    p.add_argument(
        "--models",
        default=",".join(measured.DEFAULT_MODELS),
        help=f"comma list of models (default {','.join(measured.DEFAULT_MODELS)})",
    )
    p.add_argument(
        "--speed-kmh",
        type=float,
        default=None,
        help="train speed [km/h]: bands centred in frequency f = V/wavelength "
        "instead of wavelength (the table keeps a wavelength column)",
    )
    p.add_argument(
        "--margin",
        type=float,
        default=None,
        metavar="M",
        help="skip this length at each profile end [m] (default 4 a)",
    )
    p.add_argument(
        "--boussinesq-step",
        type=int,
        default=4,
        help="evaluate Boussinesq every N positions (default 4)",
    )
    p.add_argument("--out", default="measured_out", help="output folder (default measured_out)")
    p.set_defaults(_run=functools.partial(_cmd_measured, plot=plot), _default_load=50e3)


def _cmd_measured(args: argparse.Namespace, *, plot=None) -> int:
    """``measured``: writes ``<out>/measured_bands.csv`` (and ``measured_bands.png``)."""
    from .measured import combine_levels, combine_profiles, run_models, write_csv
    from .roughness import read_profiles

    scale = 1e-3 if args.lateral_unit == "mm" else 1.0
    models = [t.strip() for t in args.models.split(",") if t.strip()]
    try:
        scene = scene_from_args(args)

        def read(files, lateral):
            if lateral is None:
                if len(files) > 1:
                    raise ValueError("--lateral is required with more than one file")
                lateral = [0.0]
            y = np.asarray(lateral) * scale
            x, r = read_profiles(
                files,
                lateral=y,
                distance_unit=args.distance_unit,
                displacement_unit=args.displacement_unit,
                resample=args.resample,
            )
            return x, (r[:, 0] if r.shape[1] == 1 else r), (None if r.shape[1] == 1 else y)

        x, r, y = read(args.files, args.lateral)
        speed = None if args.speed_kmh is None else args.speed_kmh / 3.6
        res = run_models(
            scene,
            x,
            r,
            lateral=y,
            models=models,
            speed=speed,
            margin=args.margin,
            boussinesq_step=args.boussinesq_step,
            progress=True,
        )
        extra, combined = {}, None
        if args.rail:
            xr, rr, yr = read(args.rail, args.rail_lateral)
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
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        path = write_csv(
            res,
            out / "measured_bands.csv",
            extra=extra,
            header=[
                f"files: {' '.join(args.files)}",
                f"rail: {' '.join(args.rail) if args.rail else 'none'}",
            ],
        )
        if plot is not None:
            plot(res, out / "measured_bands.png", combined=combined)
    except (ValueError, TypeError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"wrote {path}" + (f" and {out / 'measured_bands.png'}" if plot is not None else ""))
    return 0
