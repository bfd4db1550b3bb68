"""The model layer: generated models loaded at run time, parameter sets with units, the linear system.

Nothing here imports SymPy or the derivation engine; a generated module needs only NumPy.
"""

from railhunt.model.load import available_models, load_model
from railhunt.model.model import Model, ParameterInfo
from railhunt.model.parameters import Parameters
from railhunt.model.system import LinearSystem, check_speed

__all__ = ["LinearSystem", "Model", "ParameterInfo", "Parameters", "available_models", "check_speed", "load_model"]
