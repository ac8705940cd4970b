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
from ._auvform import (ScenarioError, CertificateError, WitnessError, Scenario, SimulationResult, LyapunovResult,
                       Certificate, Obligation, Hypothesis, CheckReport, AdversaryResult, ReplayResult, TuneResult,
                       CampaignResult, nearest_name)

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


@_suggesting(_auvform.verify)
def verify(scenario=None, out_dir=None, budget=60.0, threads=2):
    """Check the proof obligations O1-O4, O7, O8 rigorously (`auvform verify`); returns a Certificate."""


@_suggesting(_auvform.check_certificate)
def check_certificate(path, scenario=""):
    """Re-check a certificate.json (`auvform check-certificate`); returns a CheckReport."""


@_suggesting(_auvform.adversary)
def adversary(scenario=None, out_dir=None, starts=None, max_iter=None, time_limit=None, seed=None, objective=None,
              optimizers="all", gradient_check=True, progress=False):
    """Search the worst-case disturbance (`auvform adversary`); returns an AdversaryResult."""


@_suggesting(_auvform.replay)
def replay(scenario, disturbance):
    """Re-simulate a witness of adversary (`auvform replay`); returns a ReplayResult."""


@_suggesting(_auvform.tune)
def tune(scenario=None, out_dir=None, objective="certified", sweep=0, evaluations=60, budget=60.0,
         adversary_time_limit=20.0, adversary_iterations=10, seed=None, w_star_floor=False):
    """Find gains the proof covers (`auvform tune`); returns a TuneResult."""


@_suggesting(_auvform.campaign)
def campaign(path, out_dir=None, shard="0/1", resume=False):
    """Run a Monte Carlo campaign file (`auvform campaign`); returns a CampaignResult."""


__all__ = ["Scenario", "ScenarioError", "CertificateError", "WitnessError", "SimulationResult", "LyapunovResult",
           "Certificate", "Obligation", "Hypothesis", "CheckReport", "AdversaryResult", "ReplayResult", "TuneResult",
           "CampaignResult", "simulate", "lyapunov", "verify", "check_certificate", "adversary", "replay", "tune",
           "campaign", "nearest_name"]
