"""MuJoCo's inverse dynamics of a design's chain, cut open at P and closed by hand.

Used by ``benchmarks/bench_geometry.py`` (speed) and ``tests/test_mujoco.py`` (agreement);
MuJoCo is the ``bench`` extra. The seven bodies form an MJCF tree (thigh, shank, link 2 with
link 3 on it, link 4, the housing with the rod on a slide joint); ``mj_inverse`` gives the
tree's generalised forces for the joint motion ankleopt's kinematics computes (MuJoCo does
not solve the loop), and the two cuts at P (link 4 - link 3 pin, rod - link 3 pin) are closed
per sample by solving the 7 generalised-force equations for the hip torque, knee torque,
actuator force and the two pin forces, with the cut points' Jacobians (``mj_jac``); the ground
wrench on link 3 enters through its Jacobians.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ankleopt.geometry import LinkageGeometry
from ankleopt.kinematics import solve_kinematics
from ankleopt.simulation import Design, LoadMode, resolve_subject


def mjcf(geometry: LinkageGeometry, inertia, segments) -> str:
    """The seven bodies as an MJCF tree (planar: hinges about z, gravity along -y)."""
    def inertial(name: str) -> str:
        b = getattr(inertia, name)
        i = max(b.inertia, 1e-12)
        return (f'<inertial pos="{b.com[0]!r} {b.com[1]!r} 0" mass="{b.mass!r}" '
                f'diaginertia="{i!r} {i!r} {i!r}"/>')

    o = -(segments.shank_length + geometry.mechanism_offset)
    ax = -geometry.link1_length * math.cos(geometry.theta1)
    ay = o - geometry.link1_length * math.sin(geometry.theta1)
    return f"""<mujoco model="ankleopt chain">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option gravity="0 -9.80665 0"/>
  <worldbody>
    <body name="thigh" pos="0 0 0">
      <joint name="hip" type="hinge" axis="0 0 1"/>{inertial("thigh")}
      <body name="shank" pos="0 {-segments.thigh_length!r} 0">
        <joint name="knee" type="hinge" axis="0 0 1"/>{inertial("shank")}
        <body name="link2" pos="0 {o!r} 0">
          <joint name="q_link2" type="hinge" axis="0 0 1"/>{inertial("link2")}
          <body name="link3" pos="{geometry.link2_length!r} 0 0">
            <joint name="q_link3" type="hinge" axis="0 0 1"/>{inertial("link3")}
          </body>
        </body>
        <body name="link4" pos="{ax!r} {ay!r} 0">
          <joint name="q_link4" type="hinge" axis="0 0 1"/>{inertial("link4")}
        </body>
        <body name="housing" pos="0 {o!r} 0">
          <joint name="q_housing" type="hinge" axis="0 0 1"/>{inertial("housing")}
          <body name="rod" pos="0 0 0">
            <joint name="stroke" type="slide" axis="1 0 0"/>{inertial("rod")}
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""


def mujoco_inverse_dynamics(design: Design, gait, repeats: int = 3
                            ) -> tuple[float, float, np.ndarray] | None:
    """MuJoCo's inverse dynamics of the design over the cycle: (samples/s with the loop closed,
    samples/s of mj_inverse alone, actuator force (n,))."""
    try:
        import mujoco
    except ImportError:
        return None
    gait, _, _, inertia, segments = resolve_subject(design, gait)
    g = design.geometry
    profile = design.stroke.build(gait, g)
    k = solve_kinematics(g, profile.stroke, profile.stroke_velocity,
                         profile.stroke_acceleration)
    model = mujoco.MjModel.from_xml_string(mjcf(g, inertia, segments))
    data = mujoco.MjData(model)
    n = gait.samples
    hip = [gait.thigh_angle(i) for i in range(3)]
    knee = (gait.knee_flexion, gait.knee_flexion_velocity, gait.knee_flexion_acceleration)
    rates = [(k.theta2, k.theta2_velocity, k.theta2_acceleration),
             (k.theta3, k.theta3_velocity, k.theta3_acceleration),
             (k.theta4, k.theta4_velocity, k.theta4_acceleration),
             (k.theta_ac, k.theta_ac_velocity, k.theta_ac_acceleration)]
    q = np.empty((3, n, 7))
    for order in range(3):
        t2, t3, t4, tac = (r[order] for r in rates)
        shift = math.pi if order == 0 else 0.0
        q[order] = np.column_stack([hip[order], -knee[order], t2, shift + t3 - t2, shift + t4,
                                    shift + tac, (profile.stroke, profile.stroke_velocity,
                                                  profile.stroke_acceleration)[order]])
    stance = gait.stance.astype(float) * (design.load_mode is LoadMode.STANCE)
    force = gait.ground_reaction_force * stance[:, None]
    couple = -gait.ankle_moment * stance
    reference = np.array([*design.reference_point(), 0.0])
    ids = {name: model.body(name).id for name in ("link3", "link4", "rod")}
    jp, jr = np.zeros((3, model.nv)), np.zeros((3, model.nv))

    def point_jacobian(body: str, point: np.ndarray) -> np.ndarray:
        mujoco.mj_jac(model, data, jp, jr, point, ids[body])
        return jp[:2].copy()

    def run(close: bool) -> np.ndarray:
        matrices, rhs = np.zeros((n, 7, 7)), np.zeros((n, 7))
        matrices[:, 0, 0] = 1.0   # hip torque on the hip joint
        matrices[:, 1, 1] = -1.0  # knee torque (conjugate to flexion = -q_knee)
        matrices[:, 6, 2] = 1.0   # actuator force on the slide
        for j in range(n):
            data.qpos[:], data.qvel[:], data.qacc[:] = q[0, j], q[1, j], q[2, j]
            mujoco.mj_inverse(model, data)
            if not close:
                continue
            p = data.xpos[ids["rod"]].copy()
            ref = data.xpos[ids["link3"]] + data.xmat[ids["link3"]].reshape(3, 3) @ reference
            j3 = point_jacobian("link3", p)
            matrices[j, :, 3:5] = (j3 - point_jacobian("link4", p)).T  # link 4 on link 3 at P
            matrices[j, :, 5:7] = (point_jacobian("rod", p) - j3).T    # link 3 on rod at P
            mujoco.mj_jac(model, data, jp, jr, ref, ids["link3"])
            rhs[j] = data.qfrc_inverse - jp[:2].T @ force[j] - jr[2] * couple[j]
        if not close:
            return rhs[:, 0]
        return np.linalg.solve(matrices, rhs[..., None])[:, 2, 0]

    timings = {}
    for close in (True, False):
        run(close)
        best = math.inf
        for _ in range(repeats):
            start = time.perf_counter()
            out = run(close)
            best = min(best, time.perf_counter() - start)
        timings[close] = n / best
        if close:
            actuator = out
    return timings[True], timings[False], actuator


