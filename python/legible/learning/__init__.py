"""Learning from experience (thesis §4.3): choose the goal that puts Goal Set CHOMP in a
low-cost basin of attraction, from features of each candidate goal and the costs seen in
previous situations.

- :mod:`.features`: the six goal features of §4.3.2 (:func:`goal_features`, computed in C++),
  their per-situation domain adaptation and standardisation.
- :mod:`.attributes`: trajectory attributes (Eq. 4.21) and the attribute-to-trajectory map.
- :mod:`.learners`: SVM classification, maximum margin planning IOC (Eqs. 4.22-4.24), linear /
  GP / network regression, vanilla and data-efficient, and the random and nearest-neighbour
  baselines, all with ``fit(situations)`` / ``choose_goal(problem, goals)``.
- :mod:`.situations`: grasp-in-clutter situations with a grasp-circle goal set.
- :mod:`.dataset`: one goal-set CHOMP run per (situation, goal), in a process pool or on Ray,
  stored as Parquet rows.
"""

from .attributes import *  # noqa: F401,F403
from .features import *  # noqa: F401,F403
from .learners import *  # noqa: F401,F403
from .situations import *  # noqa: F401,F403
from .dataset import *  # noqa: F401,F403
