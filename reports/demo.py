"""The ``demo`` command's figures: the seed's scenes through the fast models, plotted.

:func:`filters.demo.write_tables` computes the cases and writes their CSV tables; this
module draws a PNG beside each table (from the table itself, :mod:`reports.figures`), so
the plot cannot drift from the numbers written:

- ``fig5_load_vs_amplitude``: blocked force on crest and trough against amplitude (Fig. 5);
- ``fig6_filter_effect_cr*``: cosine filter effect against f_ND (Fig. 6);
- ``fig8_dipped_joint``: banded filter effect of the dipped joint (Fig. 8; its profile
  table ``fig8_dipped_joint_profile`` has no plot);
- ``fig2_random_wheel``: mean filter effect of random block-braked wheel roughness (Fig. 2).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from filters.scene import Scene

from . import figures

__all__ = ["run_demo", "plot_table"]

_F_ND = "f_ND = 2a/lambda"


def plot_table(table: Path) -> Path | None:
    """Draw the PNG of one demo table beside it; None for a table without a plot."""
    table = Path(table)
    png, stem = table.with_suffix(".png"), table.stem
    if stem == "fig5_load_vs_amplitude":
        return figures.plot_load_vs_amplitude(png, table)
    if stem.startswith("fig6_filter_effect_cr"):
        cr = stem.removeprefix("fig6_filter_effect_cr")
        return figures.plot_band_curves(
            png, table, xlabel=_F_ND, title=f"Cosine filter effect, CR = {cr}"
        )
    if stem == "fig8_dipped_joint":
        return figures.plot_band_curves(
            png, table, xlabel=_F_ND, title="Dipped joint filter effect"
        )
    if stem == "fig2_random_wheel":
        return figures.plot_band_curves(
            png,
            table,
            xlabel="frequency [Hz]",
            title="Random block-braked wheel, 100 km/h",
            only_suffix="_mean_dB",
        )
    return None


def run_demo(out: Path, *, models: Sequence[str], scene: Scene | None = None) -> list[Path]:
    """Run the demo cases, write their tables and plots; return the files written.

    ``out`` [folder], ``models`` and ``scene`` as :func:`filters.demo.write_tables`, which
    computes and writes the tables; :func:`plot_table` draws each one's PNG. Returns each
    table followed by its PNG, in the order written.
    """
    from filters import demo

    written: list[Path] = []
    for table in demo.write_tables(out, models=models, scene=scene):
        png = plot_table(table)
        written += [table] if png is None else [table, png]
    return written
