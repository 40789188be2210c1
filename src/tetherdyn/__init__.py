"""tetherdyn: rotating tethers around planetary satellites.

Full 6-DOF roto-translational dynamics, averaged models, attitude analysis
and frozen orbits with the tether length as a design parameter.
"""

from .bodies import Perturber, Primary, System, earth, moon, system_preset
from .errors import InputError, TetherdynError
from .propagator import FullPropagator, InitialState, initial_state, output_grid
from .tether import Tether
from .trajectory import Trajectory

__version__ = "0.1.0"

__all__ = [
    "Primary", "Perturber", "System", "moon", "earth", "system_preset",
    "Tether", "FullPropagator", "InitialState", "initial_state", "output_grid",
    "Trajectory", "InputError", "TetherdynError", "__version__",
]
