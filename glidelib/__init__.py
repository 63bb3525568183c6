"""glidelib: flight dynamics of gliding animals.

A companion package to the executable book that reproduces and extends the
supplementary information of Yeaton, Socha & Ross (2017), "Global dynamics
of non-equilibrium gliding in animals", Bioinspir. Biomim. 12: 026013.

Angles are in radians and velocities are the rescaled (hat) quantities
unless a name says otherwise.
"""

from .curves import AeroCurves
from .equilibria import Equilibrium, classify, equilibria, equilibrium_at, tau_delta, trace_determinant
from .errors import (
    DataFileError,
    GlidelibError,
    NoEquilibriumError,
    OutOfRangeError,
    UnknownGliderError,
)
from .gliders import Glider, gliders, load_glider
from .model import (
    acceleration_magnitude,
    angle_of_attack,
    cartesian_jacobian,
    cartesian_rhs,
    glide_angle,
    polar_jacobian,
    polar_rhs,
)
from .scaling import GlideScales, epsilon, epsilon_from_wing_loading
from . import kinematics  # registers the "kinematic squirrel" glider
from .kinematics import (
    BinnedCoefficients,
    KinematicCurves,
    SquirrelTrial,
    bin_coefficients,
    bootstrap_curves,
    kinematic_curves,
    load_squirrel_trials,
    moving_window_derivative,
    select_trials,
)

__version__ = "0.1.0"

__all__ = [
    "AeroCurves",
    "BinnedCoefficients",
    "KinematicCurves",
    "SquirrelTrial",
    "bin_coefficients",
    "bootstrap_curves",
    "kinematic_curves",
    "kinematics",
    "load_squirrel_trials",
    "moving_window_derivative",
    "select_trials",
    "DataFileError",
    "Equilibrium",
    "GlideScales",
    "Glider",
    "GlidelibError",
    "NoEquilibriumError",
    "OutOfRangeError",
    "UnknownGliderError",
    "acceleration_magnitude",
    "angle_of_attack",
    "cartesian_jacobian",
    "cartesian_rhs",
    "classify",
    "epsilon",
    "epsilon_from_wing_loading",
    "equilibria",
    "equilibrium_at",
    "glide_angle",
    "gliders",
    "load_glider",
    "polar_jacobian",
    "polar_rhs",
    "tau_delta",
    "trace_determinant",
]
