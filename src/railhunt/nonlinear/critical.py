"""The nonlinear critical speed: by a speed ramp and by stepped continuation of limit cycles.

Hunting of a vehicle with saturating creep forces and real profiles is a limit cycle. Below the
linear critical speed (the Hopf point, where the centred running loses stability) a stable cycle
may coexist with the stable centred running (a subcritical Hopf bifurcation); the lowest speed of
that cycle branch (its fold) is the nonlinear critical speed.

- **ramp** (as GENSYS does): from a large disturbance above the linear critical speed, decelerate
  slowly; the nonlinear critical speed is the speed at which the oscillation of the leading
  wheelset dies out (its amplitude per cycle falls below ``threshold``).
- **continuation** (as DYTSI does): settle the cycle at the top speed, then step the speed down,
  each step starting from the previous step's final state; where the cycle is lost, bisect between
  the last speed with a cycle and the first without (each trial from the last cycle's state).

Simulation finds only stable solutions: the unstable cycle branch between the fold and the Hopf
point is not traced. The centred running's stability at each speed is that of the linearisation
(eigenvalues of the Jacobian at the centre), which also gives the Hopf point.

The pieces: :mod:`~railhunt.nonlinear.bifurcation` (the result types, the centred running's
stability and the Hopf point), :mod:`~railhunt.nonlinear.limitcycle` (one cycle and its
measurement), :mod:`~railhunt.nonlinear.stepping` (the continuation) and
:mod:`~railhunt.nonlinear.deceleration` (the ramp); every name is importable from here.
"""

from railhunt.nonlinear.bifurcation import CyclePoint, NonlinearCriticalSpeed, hopf_speed
from railhunt.nonlinear.deceleration import ramp
from railhunt.nonlinear.limitcycle import limit_cycle
from railhunt.nonlinear.stepping import continuation

__all__ = ["CyclePoint", "NonlinearCriticalSpeed", "hopf_speed", "limit_cycle", "continuation", "ramp"]
