"""auvform for Python: simulation and verification of an AUV formation controller.

The functions call the same C++ library code as the `auvform` command line (README
"Python"); a run writes the same files as the command when given ``out_dir``.

    import auvform
    r = auvform.simulate()                      # the built-in default scenario
    print(r.late_error)                         # [m]
    sc = auvform.Scenario.default()
    sc.set("defaults.control.kp", 60)           # checked by the scenario loader
    r = auvform.simulate(sc, out_dir="out/py")  # trajectory.csv, summary.json

Functions: simulate, lyapunov, verify, check_certificate, adversary, replay, tune,
campaign. Types: Scenario, SimulationResult, LyapunovResult, Certificate, Obligation,
Hypothesis, CheckReport, AdversaryResult, ReplayResult, TuneResult, CampaignResult.
Errors: ScenarioError (a bad scenario, a ValueError with FILE:LINE:COL), ValueError (a
bad argument, naming the nearest valid name), KeyboardInterrupt (Ctrl-C during a call).
Long calls release the GIL.
"""

import functools
import inspect

from . import _auvform
from ._auvform import ScenarioError, Scenario, SimulationResult, LyapunovResult, nearest_name

__version__ = _auvform.__version__


def _suggesting(cpp):
    """Wraps a keyword-only Python signature around the C++ function `cpp`: an unknown
    keyword raises TypeError naming the nearest real one (the CLI's NearestName)."""

    def decorate(python):
        signature = inspect.signature(python)

        @functools.wraps(python)
        def call(*args, **kwargs):
            try:
                bound = signature.bind(*args, **kwargs)
            except TypeError as error:
                names = list(signature.parameters)
                for key in kwargs:
                    if key not in names:
                        near = nearest_name(key, names)
                        hint = f"; did you mean '{near}'?" if near else ""
                        raise TypeError(f"{python.__name__}() got an unexpected keyword argument '{key}'{hint} "
                                        f"(its arguments: {', '.join(names)})") from None
                raise error
            bound.apply_defaults()
            return cpp(**bound.arguments)

        call.__doc__ = (python.__doc__ or "") + "\n" + (cpp.__doc__ or "")
        return call

    return decorate


@_suggesting(_auvform.simulate)
def simulate(scenario=None, out_dir=None, progress=False, callback=None):
    """Simulate a scenario (`auvform simulate`); returns a SimulationResult."""


@_suggesting(_auvform.lyapunov)
def lyapunov(scenario=None, out_dir=None, progress=False, callback=None):
    """Check the Lyapunov analysis along a run (`auvform lyapunov`); returns a LyapunovResult."""


__all__ = ["Scenario", "ScenarioError", "SimulationResult", "LyapunovResult", "simulate", "lyapunov",
           "nearest_name"]
