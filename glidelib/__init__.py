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

__version__ = "0.1.0"

__all__ = [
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
