"""The filters layer's commands (filters/cli.py): filter, measured, interaction.

The commands run here on a parser of their own, with recording plot callbacks instead of
the reports layer's figures (the application with its figures: tests/reports/test_cli.py).
"""

import argparse
import csv
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from filters import cli


class Recorder:
    """A plot callback that records its calls (positional and keyword arguments)."""

    def __init__(self):
        self.calls = []

    def __call__(self, *args, **kwargs):
        self.calls.append((args, kwargs))


def run(argv, **plots) -> int:
    """Parse ``argv`` with the filters commands registered and run the chosen one."""
    p = argparse.ArgumentParser(prog="contact-filters")
    cli.register(p.add_subparsers(dest="command", required=True), **plots)
    args = p.parse_args(argv)
    return args._run(args)


def read_table(path):
    rows = [ln for ln in path.read_text().splitlines() if not ln.startswith("#")]
    return list(csv.DictReader(rows))


def column(path, name):
    return np.array([float(row[name]) for row in read_table(path)])


def test_register_adds_the_three_commands():
    """register shall add exactly filter, measured and interaction, each with a handler."""
    p = argparse.ArgumentParser(prog="contact-filters")
    sub = p.add_subparsers(dest="command", required=True)
    cli.register(sub)
    assert set(sub.choices) == {"filter", "measured", "interaction"}
    for name, sp in sub.choices.items():
        assert callable(sp.get_default("_run")), name


def test_filter_measured_file_round_trip(tmp_path, capsys):
    """A trolley-style file in mm / um shall be filtered into CSV files with units in the
    column names, and the plot callback called once for <out>/filter_effect.png with the
    runs, the axis and the title."""
    dx_mm = 0.1
    x_mm = np.arange(6000) * dx_mm
    r_um = 5 * np.cos(2 * np.pi * x_mm / 40.0)
    f = tmp_path / "trolley.csv"
    f.write_text(
        "distance_mm;roughness_um\n"
        + "\n".join(f"{a:.4f};{b:.5f}" for a, b in zip(x_mm, r_um, strict=True))
    )
    out = tmp_path / "out"
    plot = Recorder()
    argv = ["filter", "--profile", str(f), "--distance-unit", "mm", "--displacement-unit", "um"]
    argv += ["--models", "window,mattress", "--load", "50e3", "--out", str(out)]
    assert run(argv, plot_filter_effect=plot) == 0
    res = read_table(out / "profile_results.csv")
    assert {"x_c_m", "r_m", "q_window_m", "F_mattress_N"} <= set(res[0])
    # a 40 mm wavelength (f_ND ~ 0.27) is passed with little attenuation
    q = column(out / "profile_results.csv", "q_mattress_m")
    assert np.max(np.abs(q)) == pytest.approx(5e-6, rel=0.15)
    eff = read_table(out / "filter_effect.csv")
    assert "wavelength_m" in eff[0] and "filter_effect_window_dB" in eff[0]
    ((args, kwargs),) = plot.calls
    # drawn into the staging folder, whose files then move to --out together
    assert args[0].name == "filter_effect.png"
    assert [r.model for r in args[1]] == ["window", "mattress"]
    assert kwargs == {"axis": "wavelength", "title": f"measured profile {f}"}
    assert "filter_effect.csv, filter_effect.png" in capsys.readouterr().err


def test_filter_without_plot_writes_tables_only(tmp_path, capsys):
    """Without a plot callback the filter command shall write its two tables, no PNG."""
    argv = ["filter", "--shape", "cosine", "--models", "window", "--out", str(tmp_path)]
    assert run(argv) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "filter_effect.csv",
        "profile_results.csv",
    ]
    assert capsys.readouterr().err.rstrip().endswith("profile_results.csv, filter_effect.csv")


def test_filter_requires_displacement_unit(tmp_path, capsys):
    """A measured file without a declared displacement unit shall be refused."""
    f = tmp_path / "p.txt"
    f.write_text("0 0\n1 1\n")
    assert run(["filter", "--profile", str(f), "--out", str(tmp_path / "o")]) == 2
    assert "--displacement-unit is required" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_bad_scene_value_is_a_clean_error(capsys, tmp_path):
    """A non-physical load shall give exit code 2 and a message naming it, not a traceback."""
    with pytest.raises(SystemExit) as e:
        run(["filter", "--shape", "dipped", "--load", "-5", "--out", str(tmp_path)])
    assert e.value.code == 2
    assert "argument --load: must be > 0 [N], got '-5'" in capsys.readouterr().err


def test_unknown_model_is_refused_by_the_parser(capsys):
    """An unregistered model name shall be refused at parsing, naming the registered ones."""
    with pytest.raises(SystemExit):
        run(["filter", "--shape", "cosine", "--models", "window,nope"])
    assert "unknown model 'nope'" in capsys.readouterr().err


def test_filter_dipped_joint_answers_the_load_question(tmp_path):
    """The README's dipped-joint example shall run: q at constant load is written and the
    blocked-force columns are empty (the plateau r = h is not the undisturbed rail level)."""
    argv = ["filter", "--shape", "dipped", "--load", "50e3", "--models", "mattress"]
    assert run([*argv, "--out", str(tmp_path)]) == 0
    table = tmp_path / "profile_results.csv"
    assert np.all(np.isnan(column(table, "F_mattress_N")))
    # far from the joint the rail is flat at r = h and q = h (within the sampling offset)
    far = np.abs(column(table, "x_c_m")) > 0.53
    assert np.allclose(column(table, "q_mattress_m")[far], 3e-3, rtol=0, atol=1e-8)


# --- measured --------------------------------------------------------------------------


def _write_lines(tmp_path, x, r, prefix="w"):
    paths = []
    for j in range(r.shape[1]):
        p = tmp_path / f"{prefix}{j}.txt"
        p.write_text(
            "\n".join(f"{xi * 1e3:.6f} {ri * 1e6:.9f}" for xi, ri in zip(x, r[:, j], strict=True))
        )
        paths.append(str(p))
    return paths


def test_measured_writes_table_with_combined_rail(tmp_path, cosine_lines):
    """The measured command shall write the band table and pass the result and its combined
    level to the plot; the combined column shall be the energy sum of the wheel and rail
    levels (to the table's 6 significant digits), and the profile-sum column the level of
    the summed lines: at 50 mm amplitudes 1+2, 2+2, 3+2 um, energy mean
    10 log10((9 + 16 + 25) / 6) dB re 1 um."""
    x, r = cosine_lines.x, cosine_lines.r
    wheel = _write_lines(tmp_path, x, r, "w")
    rail = _write_lines(tmp_path, x, r[:, 1:2], "r")
    out = tmp_path / "out"
    plot = Recorder()
    argv = ["measured", *wheel, "--lateral=-8,0,8", "--distance-unit", "mm"]
    argv += ["--displacement-unit", "um", "--models", "window,mattress", "--rail", *rail]
    argv += ["--margin", str(cosine_lines.margin), "--out", str(out)]
    assert run(argv, plot_measured=plot) == 0
    table = read_table(out / "measured_bands.csv")
    assert {
        "mattress_filter_effect_dB",
        "combined_energy_sum_dB_re_1um",
        "combined_profile_sum_dB_re_1um",
    } <= set(table[0])
    row50 = min(table, key=lambda rw: abs(float(rw["wavelength_m"]) - 0.05))
    assert_allclose(
        # the tapered band analysis reads a cosine +0.013 dB high (taper re-colouring)
        float(row50["combined_profile_sum_dB_re_1um"]),
        10 * math.log10(50 / 6),
        atol=0.02,
    )
    for row in table:
        lw = float(row["input_level_dB_re_1um"])
        lr = float(row["rail_level_dB_re_1um"])
        if math.isfinite(lw) and math.isfinite(lr) and lw > -100 and lr > -100:
            expect = 10 * math.log10(10 ** (lw / 10) + 10 ** (lr / 10))
            assert_allclose(float(row["combined_energy_sum_dB_re_1um"]), expect, atol=1e-3)
    ((args, kwargs),) = plot.calls
    assert args[1].name == "measured_bands.png"  # in the staging folder, then moved to out
    assert list(args[0].equivalent_level) == ["window", "mattress"]
    stored = column(out / "measured_bands.csv", "combined_energy_sum_dB_re_1um")
    assert_allclose(kwargs["combined"], stored, rtol=1e-5, atol=0)


def test_measured_reports_bad_input(tmp_path, capsys, cosine_lines):
    """Several files without --lateral shall fail with exit status 2 and a message."""
    wheel = _write_lines(tmp_path, cosine_lines.x, cosine_lines.r[:, :2], "w")
    argv = ["measured", *wheel, "--distance-unit", "mm", "--displacement-unit", "um"]
    assert run([*argv, "--out", str(tmp_path / "o")]) == 2
    assert "--lateral" in capsys.readouterr().err
