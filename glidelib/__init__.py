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
from . import constant, fit_report, scaling_table, stability
from .constant import node_focus_boundary, simulate_glide
from .scaling_table import epsilon_table
from .stability import (
    check_criteria,
    derive_equilibrium_jacobian,
    saddle_criterion,
    stability_along_branch,
    stability_criterion,
    stable_equilibrium_criterion,
)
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
    "check_criteria",
    "classify",
    "compare_with_supplement",
    "derive_equilibrium_jacobian",
    "epsilon",
    "epsilon_from_wing_loading",
    "epsilon_table",
    "equilibria",
    "equilibrium_at",
    "fit_polar_field",
    "glide_angle",
    "gliders",
    "load_glider",
    "manifold_expansion",
    "node_focus_boundary",
    "polar_expansion",
    "polar_jacobian",
    "polar_rhs",
    "saddle_criterion",
    "saddle_node_fold",
    "simulate_glide",
    "stability_along_branch",
    "stability_criterion",
    "stable_equilibrium_criterion",
    "tau_delta",
    "terminal_velocity_manifold",
    "trace_determinant",
]

# velocity polar diagrams (issue 3)
from . import widgets  # noqa: E402
from .integrate import Trajectory, integrate  # noqa: E402
from .plotting.polar import plot_polar_diagram  # noqa: E402
from .polar import GlideHistory, PolarDiagram, Separatrix, glide_history, polar_diagram  # noqa: E402

__all__ += [
    "GlideHistory",
    "PolarDiagram",
    "Separatrix",
    "Trajectory",
    "glide_history",
    "integrate",
    "plot_polar_diagram",
    "polar_diagram",
]
