"""glidelib: flight dynamics of gliding animals.

A companion package to the executable book that reproduces and extends the
supplementary information of Yeaton, Socha & Ross (2017), "Global dynamics
of non-equilibrium gliding in animals", Bioinspir. Biomim. 12: 026013.

Angles are in radians and velocities are the rescaled (hat) quantities
unless a name says otherwise.
"""

from .bifurcation import BifurcationDiagram, EquilibriumBranch, FoldPoint, HopfPoint, bifurcation_diagram
from .curves import AeroCurves
from .cycles import LimitCycle, LimitCycleBranch, limit_cycle_branch, periodic_orbit
from .equilibria import Equilibrium, classify, equilibria, equilibrium_at, tau_delta, trace_determinant
from .errors import (
    DataFileError,
    GlidelibError,
    NoEquilibriumError,
    OutOfRangeError,
    UnknownGliderError,
)
from .hopf import HopfAnalysis, hopf_analysis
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

__version__ = "0.1.0"

__all__ = [
    "BifurcationDiagram",
    "EquilibriumBranch",
    "FoldPoint",
    "HopfAnalysis",
    "HopfPoint",
    "LimitCycle",
    "LimitCycleBranch",
    "bifurcation_diagram",
    "hopf_analysis",
    "limit_cycle_branch",
    "periodic_orbit",
    "AeroCurves",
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
