"""Command line: ``contact-filters``.

Sub-commands
------------
demo         the seed's scenes through every fast model (CSV + PNG into --out)
filter       one roughness profile (a measured file or a named shape) through chosen models
measured     several measured lines (one file per lateral position) through every model
interaction  time-domain wheel/rail interaction with the contact filter at every step
reference    generate or check the stored reference data (validation/reference/)
report       the HTML report with renders, built from the stored data

Run ``contact-filters <command> --help`` for the options of each.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ._io import scene_comment as _scene_comment
from ._io import write_csv as _write_csv
from .models import FAST_MODELS, MODELS
from .scene import STEEL_E, STEEL_NU, Scene

__all__ = ["main", "build_parser"]


def _add_scene_args(p: argparse.ArgumentParser, *, default_load: float | None = 50e3) -> None:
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


def _scene(args: argparse.Namespace) -> Scene:
    kw = dict(
        wheel_radius=args.wheel_radius,
        rail_radius=args.rail_radius,
        youngs_modulus=args.youngs_modulus,
        poisson_ratio=args.poisson_ratio,
    )
    if args.approach is not None:
        return Scene(**kw, approach=args.approach)
    return Scene(**kw, load=args.load if args.load is not None else args._default_load)


def _models(text: str) -> list[str]:
    names = [t.strip() for t in text.split(",") if t.strip()]
    for n in names:
        if n not in MODELS:
            raise argparse.ArgumentTypeError(f"unknown model {n!r}; choose from {sorted(MODELS)}")
    return names


def build_parser() -> argparse.ArgumentParser:
    """The ``contact-filters`` argument parser."""
    p = argparse.ArgumentParser(
        prog="contact-filters",
        description=(
            "Wheel/rail contact filters for rolling-noise prediction: equivalent roughness at "
            "constant load, blocked force at imposed approach and one-third-octave filter "
            "effects from the window, 2-D mattress, Remington (and, where installed, "
            "Boussinesq, 3-D DPRS and finite-element) models. All quantities in SI units."
        ),
        epilog="Example: contact-filters filter --shape dipped --load 50e3 --out out/dipped",
    )
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    d = sub.add_parser(
        "demo",
        help="the seed's scenes through every fast model (CSV + PNG)",
        description="Reproduce the seed's Figs 2, 5, 6 and 8 with the fast "
        "models and write CSV tables and PNG plots to --out.",
    )
    d.add_argument("--out", type=Path, default=Path("out/demo"), help="output folder")
    d.add_argument(
        "--models",
        type=_models,
        default=list(FAST_MODELS),
        help=f"comma-separated models (default {','.join(FAST_MODELS)})",
    )

    f = sub.add_parser(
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
        type=_models,
        default=list(FAST_MODELS),
        help=f"comma-separated models (default {','.join(FAST_MODELS)})",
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
    _add_scene_args(f)
    _add_scene_args(d, default_load=50e3)

    ref = sub.add_parser(
        "reference",
        help="generate or check the stored reference data",
        description=(
            "Generate the reference data of validation/reference/ (offline; FE cases take "
            "hours) or check the stored files against their schema and checksums. An "
            "interrupted generation resumes where it stopped."
        ),
    )
    ref_sub = ref.add_subparsers(dest="action", required=False, metavar="ACTION")
    gen = ref_sub.add_parser("generate", help="compute and store reference cases")
    gen.add_argument(
        "--case", action="append", default=None, help="case name (repeatable; default: every case)"
    )
    gen.add_argument(
        "--model",
        action="append",
        default=None,
        help="model name (repeatable; default: boussinesq and fem)",
    )
    gen.add_argument(
        "--level",
        "--resolution",
        dest="level",
        action="append",
        default=None,
        help="accuracy level, e.g. fine or coarse (repeatable; default: all levels of the model)",
    )
    gen.add_argument(
        "--directory", type=Path, default=None, help="output folder (default validation/reference)"
    )
    chk = ref_sub.add_parser("check", help="verify stored files (schema, checksum)")
    chk.add_argument("--directory", type=Path, default=None)
    ref.add_argument("--check", action="store_true", help="same as 'reference check'")

    # sub-commands with their own parsers (delegated in main())
    sub.add_parser(
        "measured",
        add_help=False,
        help="several measured line files through every model (see measured --help)",
    )
    sub.add_parser(
        "interaction",
        add_help=False,
        help="time-domain wheel/rail interaction (see interaction --help)",
    )
    return p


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


def _cmd_filter(args: argparse.Namespace) -> int:
    from . import analysis

    scene = _scene(args)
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
    from reports import figures

    figures.plot_filter_effect(out / "filter_effect.png", runs, axis=args.axis, title=label)
    for run in runs:
        print(
            f"  {run.model:10s} {run.positions.size} positions in {run.seconds:.3g} s",
            file=sys.stderr,
        )
    print(
        f"contact-filters: wrote {out}/profile_results.csv, filter_effect.csv, filter_effect.png",
        file=sys.stderr,
    )
    return 0


def _progress(iterable, **kw):
    from tqdm import tqdm

    return tqdm(iterable, file=sys.stderr, leave=False, **kw)


def _cmd_demo(args: argparse.Namespace) -> int:
    from . import demo

    scene = _scene(args)
    t0 = time.perf_counter()
    written = demo.run_demo(args.out, models=args.models, scene=scene)
    print(
        f"contact-filters: demo finished in {time.perf_counter() - t0:.1f} s; wrote:",
        file=sys.stderr,
    )
    for pth in written:
        print(f"  {pth}", file=sys.stderr)
    return 0


def _cmd_reference(args: argparse.Namespace) -> int:
    from validation import cases, store

    directory = args.directory or store.REFERENCE_DIR
    if args.action == "check":
        schemas = {}
        for stem in sorted(p.stem for p in Path(directory).glob("*.json")):
            case = stem.split("__")[0]
            if case in cases.CASES:
                schemas[stem] = cases.schema(case)
        problems = store.check(directory=directory, schemas=schemas)
        n = len(list(Path(directory).glob("*.json")))
        for pr in problems:
            print(f"contact-filters: {pr}", file=sys.stderr)
        print(
            f"contact-filters: checked {n} reference files: "
            f"{'all sound' if not problems else f'{len(problems)} problem(s)'}",
            file=sys.stderr,
        )
        return 0 if not problems else 1
    names = args.case or list(cases.CASES)
    models = args.model or ["boussinesq", "fem"]
    for m in models:
        levels = args.level or list(cases.LEVELS.get(m, {}))
        for case in names:
            for lv in levels:
                path = cases.generate(case, m, lv, directory=directory)
                print(f"contact-filters: wrote {path}", file=sys.stderr)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``contact-filters``; returns the process exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] == "interaction":
        from .interaction.cli import cli_main

        return cli_main(argv[1:])
    if argv and argv[0] == "measured":
        from .measured import cli_main

        return cli_main(argv[1:])
    if argv and argv[0] == "report":
        from reports.cli import cli_main

        return cli_main(argv[1:])
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command == "reference" and args.action is None:
        if not args.check:
            parser.error("reference needs an action: generate or check (or --check)")
        args.action = "check"
        args.directory = None
    handlers = {"demo": _cmd_demo, "filter": _cmd_filter, "reference": _cmd_reference}
    try:
        return handlers[args.command](args)
    except (ValueError, TypeError) as exc:
        print(f"contact-filters: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
