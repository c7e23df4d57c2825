"""Time-domain wheel/rail interaction with the contact filter at every step.

Seed section 5.3 and Fig. 9: a wheel (unsprung mass, 'modal' spring, 3 kg contact
mass) on a rail (fourth-order state space fitted to the point receptance of a
Timoshenko beam on a pad-sleeper-ballast support) rolls over roughness; the contact
force comes from the Hertz spring fed with quasi-statically filtered roughness (run
(a)), or from the 2-D mattress evaluated at every step on the raw roughness (run (b)),
or from another model tagged ``time_domain`` there (the window, the elastic line), all
with loss of contact.

Modules: :mod:`.track` (beam receptance and its fit), :mod:`.vehicle` (wheel),
:mod:`.contact` (the contact laws, looked up by name in the models' modules),
:mod:`.simulate` (time stepping, spectra, files), :mod:`.cases` (named roughness cases),
:mod:`.cli` (command line).
"""

import importlib
import sys
import types

#: public name -> the submodule defining it. Imported on first use, so that the command
#: line (which lists the cases and contact laws) starts without numba and the compiled
#: stepper; ``from filters.interaction import simulate`` works as for eager imports.
_EXPORTS: dict[str, str] = {
    **dict.fromkeys(("CASES", "CaseProfile", "case_profile", "simulate_case"), "cases"),
    "cli_main": "cli",
    **dict.fromkeys(
        (
            "BandSpectra",
            "InteractionOptions",
            "InteractionResult",
            "band_spectra",
            "default_rail_model",
            "linear_force",
            "simulate",
            "write_csv",
        ),
        "simulate",
    ),
    **dict.fromkeys(
        (
            "RailFit",
            "RailModel",
            "TrackParameters",
            "euler_bernoulli_receptance",
            "fit_rail_model",
            "point_receptance",
            "support_stiffness",
        ),
        "track",
    ),
    **dict.fromkeys(("WheelParameters", "wheel_receptance"), "vehicle"),
}

__all__ = list(_EXPORTS)


class _Package(types.ModuleType):
    """This package, its exports resolved on first use (:data:`_EXPORTS`)."""

    def __getattr__(self, name: str):
        if name not in _EXPORTS:
            raise AttributeError(f"module {self.__name__!r} has no attribute {name!r}")
        module = importlib.import_module(f"{self.__name__}.{_EXPORTS[name]}")
        value = getattr(module, name)
        setattr(self, name, value)
        return value

    def __setattr__(self, name: str, value) -> None:
        # Importing the submodule ``simulate`` binds it on the package; the package's
        # ``simulate`` is that submodule's function of the same name.
        if name == "simulate" and isinstance(value, types.ModuleType):
            value = value.simulate
        super().__setattr__(name, value)

    def __dir__(self):
        return sorted({*super().__dir__(), *__all__})


sys.modules[__name__].__class__ = _Package
