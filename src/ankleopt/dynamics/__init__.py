"""Inverse dynamics of the whole chain: Newton-Euler for seven bodies, 21 equations.

Bodies (``docs/conventions.md``): thigh, shank (with link 1 and the actuator mount), link 2,
link 4, link 3 with the foot, actuator housing, actuator rod. Each gives three planar
Newton-Euler equations (seed Eq. 3 is link 4's), 21 in all, linear in the 21 unknowns

==========  ========================================================  =======
index       unknown                                                   unit
==========  ========================================================  =======
0, 1        hip pin force, ground on thigh (x, y)                     N
2           hip torque (pelvis on thigh, + counter-clockwise/flexor)  N m
3, 4        knee pin force, thigh on shank                            N
5           knee torque (conjugate to knee flexion, + flexor)         N m
6, 7        O: shank on link 2                                        N
8, 9        A: shank on link 4                                        N
10, 11      B: link 2 on link 3                                       N
12, 13      P: link 4 on link 3                                       N
14, 15      housing pivot (at O): shank on housing                    N
16, 17      rod pivot (at P): link 3 (or link 4) on rod               N
18          prismatic joint normal force, housing on rod, along n     N
19          prismatic joint moment, housing on rod                    N m
20          actuator force, housing on rod along u = (P - O)/|P - O|  N
==========  ========================================================  =======

with the hip angle, knee angle and stroke as the inputs. The system is assembled for all
samples at once and solved batched. Two independent checks live here too: the generalized
forces by virtual work (:func:`virtual_work_forces`) and the mechanical energy
(:func:`mechanical_energy`), for the power balance.
"""

from ankleopt.dynamics import batched
from ankleopt.dynamics.checks import load_power, mechanical_energy, virtual_work_forces
from ankleopt.dynamics.loads import ExternalLoads, PointForce, body_of, ground_wrench
from ankleopt.dynamics.motion import (
    BODIES,
    FRAMES,
    GRAVITY,
    UNKNOWNS,
    ChainMotion,
    FrameMotion,
    chain_motion,
)
from ankleopt.dynamics.newton_euler import NewtonEulerSolution, newton_euler

__all__ = [
    "BODIES", "FRAMES", "GRAVITY", "UNKNOWNS", "ChainMotion", "ExternalLoads", "FrameMotion",
    "NewtonEulerSolution", "PointForce", "batched", "body_of", "chain_motion", "ground_wrench",
    "load_power", "mechanical_energy", "newton_euler", "virtual_work_forces",
]
