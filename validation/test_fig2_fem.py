"""The finite-element rows of the Fig. 2 analogue (random roughness, 2.5-4 kHz).

In these bands the 2-D mattress and the 3-D DPRS differ by 5-8 dB (the stored Fig. 2
analogue), so a reference that arbitrates between them must be good to about 1 dB:
the FE at its two mesh resolutions shall agree within 1 dB per band, and the Boussinesq
solver on the same 2-D map (the 3-D reference of the whole Fig. 2 analogue) shall agree
with the finer FE within 1 dB per band. A band the reference attenuates by more than
30 dB (its q carries less than 0.1 % of the input's energy there; one Fourier component
of the short realisation can fall into the contact's notch) is compared as "below
-30 dB" only: both levels shall be below -30 dB, since the dB value of a near-cancellation
is not resolved by either model (measured: -45 and -53 dB at FE resolutions 3 and 4).
"""

import numpy as np
import pytest

from validation import fig2_random as fig2


@pytest.fixture(scope="module")
def fem_bands():
    try:
        return fig2.load_fem_bands()
    except FileNotFoundError as exc:
        pytest.fail(str(exc))


def _fem_columns(data):
    cols = sorted((k for k in data if k.startswith("fem_res")), key=lambda k: float(k[7:-3]))
    assert len(cols) >= 2, f"two FE resolutions needed, stored: {cols}"
    return cols


FLOOR_DB = -30.0


def _agree(a, b):
    """Per band: within 1 dB, or both below the floor."""
    return (np.abs(a - b) <= 1.0) | ((a < FLOOR_DB) & (b < FLOOR_DB))


def test_fem_bands_converged(fem_bands):
    """The two finest FE meshes shall agree within 1 dB in every band (or both lie below
    -30 dB)."""
    coarse, fine = _fem_columns(fem_bands)[-2:]
    ok = _agree(fem_bands[fine], fem_bands[coarse])
    assert ok.all(), (fine, coarse, np.round(fem_bands[fine] - fem_bands[coarse], 2))


def test_boussinesq_agrees_with_fem_on_random_roughness(fem_bands):
    """The Boussinesq solver on the 2-D map shall agree with the finest FE within 1 dB in
    every band (or both lie below -30 dB)."""
    fine = _fem_columns(fem_bands)[-1]
    ok = _agree(fem_bands["boussinesq_dB"], fem_bands[fine])
    d = fem_bands["boussinesq_dB"] - fem_bands[fine]
    assert ok.all(), (fem_bands["frequency_Hz"], np.round(d, 2))
