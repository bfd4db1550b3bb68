"""railhunt: lateral (hunting) dynamics of railway vehicles from symbolically derived equations.

The public names below are imported on first use (a module ``__getattr__``, PEP 562), so that
``import railhunt`` and ``railhunt --help`` do not load NumPy and the analysis modules before they are needed.
The subpackages (``railhunt.model``, ``railhunt.stability``, ...) are reachable as attributes the same way.

Examples
--------
>>> import railhunt
>>> model = railhunt.load_model("coach17")
>>> result = railhunt.critical_speed(model.system(model.parameters()))
>>> result.status
'critical'
"""

import importlib
import importlib.util

from railhunt.errors import ModelNotFoundError, ParameterError, RailhuntError, UnitError

__all__ = [
    "CriticalSpeed",
    "LinearSystem",
    "Mode",
    "Model",
    "ModelNotFoundError",
    "ParameterError",
    "Parameters",
    "RailhuntError",
    "UnitError",
    "available_models",
    "critical_speed",
    "eigen",
    "load_model",
    "modes",
    "spectral_abscissa",
]

__version__ = "0.1.0"

#: Where each lazily imported public name lives.
_HOMES = {
    "LinearSystem": "railhunt.model",
    "Model": "railhunt.model",
    "Parameters": "railhunt.model",
    "available_models": "railhunt.model",
    "load_model": "railhunt.model",
    "CriticalSpeed": "railhunt.stability.critical",
    "critical_speed": "railhunt.stability.critical",
    "Mode": "railhunt.stability.modes",
    "eigen": "railhunt.stability.modes",
    "modes": "railhunt.stability.modes",
    "spectral_abscissa": "railhunt.stability.modes",
}


def __getattr__(name: str):
    home = _HOMES.get(name)
    if home is not None:
        value = getattr(importlib.import_module(home), name)
    elif not name.startswith("_") and importlib.util.find_spec(f"railhunt.{name}") is not None:
        value = importlib.import_module(f"railhunt.{name}")  # a subpackage or module, e.g. railhunt.stability
    else:
        raise AttributeError(f"module 'railhunt' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list:
    return sorted(set(globals()) | set(__all__))
