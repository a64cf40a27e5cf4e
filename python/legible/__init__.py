"""legible: observer-aware motion planning (functional, predictable, legible, deceptive motion).

A C++17 core (robot models, FCL collision checking, CHOMP with sparse constraint projection,
the observer's goal inference and the legibility functionals, OMPL baselines) under a thin
Python layer. See README.md for a tour and ``legible.cli`` for the command line.
"""

# Developer builds put the compiled module in <build>/python/legible/; joining every
# "legible" directory on sys.path lets `from . import _core` find it there.
__path__ = __import__("pkgutil").extend_path(__path__, __name__)

from ._core import FileError, InvalidArgumentError, ModelError, PlanningError
from .robots import *  # noqa: F401,F403
from .world import *  # noqa: F401,F403
from .optimization import *  # noqa: F401,F403
from .constraints import *  # noqa: F401,F403
from .observer import *  # noqa: F401,F403
from .planning import *  # noqa: F401,F403
from .functional import *  # noqa: F401,F403
from .demonstrations import *  # noqa: F401,F403
from .collision import *  # noqa: F401,F403
from . import log, timing, trajectory_io, viz  # noqa: F401
from .goals import *  # noqa: F401,F403
from . import norms, robots, scenes  # noqa: F401
from . import io, language, pointing  # noqa: F401
from . import collaboration, metrics, teleop  # noqa: F401
from . import pipelines  # noqa: F401
from . import learning  # noqa: F401
from . import familiarity, sequences  # noqa: F401
from . import regions, observers, channels  # noqa: F401

__version__ = "0.1.0"
