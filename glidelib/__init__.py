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
from .expansion import PolarExpansion, compare_with_supplement, fit_polar_field, polar_expansion
from .manifolds import (
    ManifoldExpansion,
    TerminalVelocityManifold,
    manifold_expansion,
    saddle_node_fold,
    terminal_velocity_manifold,
)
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

__version__ = "0.1.0"

__all__ = [
    "AeroCurves",
    "DataFileError",
    "Equilibrium",
    "GlideScales",
    "Glider",
    "ManifoldExpansion",
    "PolarExpansion",
    "TerminalVelocityManifold",
    "GlidelibError",
    "NoEquilibriumError",
    "OutOfRangeError",
    "UnknownGliderError",
    "acceleration_magnitude",
    "angle_of_attack",
    "cartesian_jacobian",
    "cartesian_rhs",
    "classify",
    "compare_with_supplement",
    "epsilon",
    "epsilon_from_wing_loading",
    "equilibria",
    "equilibrium_at",
    "fit_polar_field",
    "glide_angle",
    "gliders",
    "load_glider",
    "manifold_expansion",
    "polar_expansion",
    "polar_jacobian",
    "polar_rhs",
    "saddle_node_fold",
    "tau_delta",
    "terminal_velocity_manifold",
    "trace_determinant",
]
