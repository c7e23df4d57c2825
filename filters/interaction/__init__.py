"""Time-domain wheel/rail interaction with the contact filter at every step.

Seed section 5.3 and Fig. 9: a wheel (unsprung mass, 'modal' spring, 3 kg contact
mass) on a rail (fourth-order state space fitted to the point receptance of a
Timoshenko beam on a pad-sleeper-ballast support) rolls over roughness; the contact
force comes from the Hertz spring fed with quasi-statically filtered roughness (run
(a)), or from the 2-D mattress evaluated at every step on the raw roughness (run (b)),
both with loss of contact.

Modules: :mod:`.track` (beam receptance and its fit), :mod:`.vehicle` (wheel),
:mod:`.contact` (the contact laws, looked up by name in the models' modules),
:mod:`.simulate` (time stepping, spectra, files), :mod:`.cases` (named roughness cases),
:mod:`.cli` (command line).
"""

from .cases import CASES, CaseProfile, case_profile, simulate_case
from .cli import cli_main
from .simulate import (
    BandSpectra,
    InteractionOptions,
    InteractionResult,
    band_spectra,
    default_rail_model,
    linear_force,
    simulate,
    write_csv,
)
from .track import (
    RailFit,
    RailModel,
    TrackParameters,
    euler_bernoulli_receptance,
    fit_rail_model,
    point_receptance,
    support_stiffness,
)
from .vehicle import WheelParameters, wheel_receptance

__all__ = [
    "CASES",
    "CaseProfile",
    "case_profile",
    "simulate_case",
    "cli_main",
    "BandSpectra",
    "InteractionOptions",
    "InteractionResult",
    "band_spectra",
    "default_rail_model",
    "linear_force",
    "simulate",
    "write_csv",
    "RailFit",
    "RailModel",
    "TrackParameters",
    "euler_bernoulli_receptance",
    "fit_rail_model",
    "point_receptance",
    "support_stiffness",
    "WheelParameters",
    "wheel_receptance",
]
