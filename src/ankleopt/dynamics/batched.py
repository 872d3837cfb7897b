"""The full chain for many geometries at once: kinematics and the 21 equations, compiled.

:func:`ankleopt.simulate` solves one geometry over the samples of a cycle: the closed-form
kinematics (:mod:`ankleopt.kinematics.linkage`), the chain's motion
(:func:`ankleopt.dynamics.chain_motion`) and the 21 Newton-Euler equations by block elimination
(:func:`ankleopt.dynamics.newton_euler`, ``method="structured"``). A geometry search needs that
for thousands of geometries; :func:`batched_inverse_dynamics` does it for G geometries x n
samples in one compiled kernel (numba, parallel over geometries), each (geometry, sample) pair
independent, with the same equations in the same elimination order:

* the linkage in closed form without inverse trigonometry: the interior angles of the
  triangles O-A-P and O-B-P enter only through their cosines (the law of cosines) and sines
  (``sqrt(1 - c^2)``, signed by the branch), so each link direction ``exp(i theta)`` is a
  product of unit complex numbers (``theta_ac = theta1 + s1 alpha_O`` and so on, as
  :func:`ankleopt.kinematics.closed_form_angles`);
* the angular rates from the differentiated loop equations (:func:`angular_rates`'s formulas);
* every frame's origin, velocity and acceleration from the thigh down (the shank turned by pi
  is the mechanism frame; ``chain_motion``'s construction);
* the joints' requirements ``m (a_G - g) - F_ext`` and ``I alpha - M_ext`` and the block
  elimination of ``newton_euler``'s structured solver.

Inertia may depend on the geometry (link 2 and 4 are bars of their lengths, the prosthesis frame
lies along link 1 at the mechanism offset): :func:`batched_inertia` vectorises
:meth:`ankleopt.inertia.ChainInertia.default` over geometries. The tests hold every one of the
21 unknowns equal to the single-design path to 1e-9 relative on random valid geometries.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numba import njit, prange
from numpy.typing import ArrayLike, NDArray

from ankleopt.dynamics.motion import BODIES, GRAVITY, UNKNOWNS
from ankleopt.errors import DesignError
from ankleopt.geometry import LinkageGeometry
from ankleopt.inertia import (
    PROSTHESIS_FRAME_MASS,
    WINTER_SHANK,
    BodyInertia,
    ChainInertia,
    LegSegments,
)

Array = NDArray[np.float64]

#: Columns of :attr:`GeometryBatch.table`, the per-geometry constants the kernel reads.
GEOMETRY_COLUMNS = ("link1_length", "link2_length", "link3_length", "link4_length", "theta1",
                    "mechanism_offset", "oap_sign", "obp_sign")
#: Columns of a body's row in the inertia table (G, 7, 4): mass [kg], CoM x, y in the body's
#: frame [m], moment of inertia about the CoM [kg m^2].
INERTIA_COLUMNS = ("mass", "com_x", "com_y", "inertia")


@dataclass(frozen=True)
class GeometryBatch:
    """G linkage geometries as one table, (G, 8) in :data:`GEOMETRY_COLUMNS` order (SI).

    Attributes
    ----------
    geometries : tuple of LinkageGeometry
        The geometries, each valid (:class:`~ankleopt.geometry.LinkageGeometry` checks it).
    table : ndarray
        (G, 8): the four link lengths [m], ``theta1`` [rad], the mechanism offset [m] and the
        branch signs (-1 clockwise) of O-A-P and O-B-P.
    """

    geometries: tuple[LinkageGeometry, ...]
    table: Array

    @classmethod
    def of(cls, geometries: Sequence[LinkageGeometry]) -> GeometryBatch:
        """The batch of ``geometries`` (one or more)."""
        geometries = tuple(geometries)
        if not geometries:
            raise DesignError("a geometry batch needs at least one geometry")
        table = np.array([[g.link1_length, g.link2_length, g.link3_length, g.link4_length,
                           g.theta1, g.mechanism_offset, g.branch.oap_sign, g.branch.obp_sign]
                          for g in geometries], dtype=float)
        return cls(geometries, table)

    def __len__(self) -> int:
        return len(self.geometries)

    def column(self, name: str) -> Array:
        """One column (G,) of :attr:`table`."""
        return self.table[:, GEOMETRY_COLUMNS.index(name)]


def _row(body: BodyInertia) -> tuple[float, float, float, float]:
    return (body.mass, body.com[0], body.com[1], body.inertia)


def batched_inertia(batch: GeometryBatch, *, body_mass: float, height: float,
                    segments: LegSegments | None = None,
                    overrides: Mapping[str, BodyInertia] | None = None) -> Array:
    """:meth:`ChainInertia.default` (with ``overrides`` replacing bodies) for every geometry.

    Parameters
    ----------
    batch : GeometryBatch
    body_mass, height : float
        [kg], [m], as :meth:`ChainInertia.default`.
    segments : LegSegments, optional
        Default Winter's fractions of ``height``.
    overrides : mapping, optional
        Bodies replacing the defaults (the same for every geometry), as
        ``Design.inertia_overrides``.

    Returns
    -------
    ndarray
        (G, 7, 4): bodies in :data:`ankleopt.dynamics.BODIES` order, columns
        :data:`INERTIA_COLUMNS`.
    """
    first = ChainInertia.default(body_mass=body_mass, height=height,
                                 geometry=batch.geometries[0], segments=segments)
    segments = segments or LegSegments.anthropometric(height)
    g = len(batch)
    table = np.empty((g, len(BODIES), 4))
    for index, name in enumerate(BODIES):  # the geometry-independent bodies
        table[:, index] = _row(getattr(first, name))
    l1, l2, l4 = (batch.column(f"link{k}_length") for k in (1, 2, 4))
    theta1, offset = batch.column("theta1"), batch.column("mechanism_offset")
    for name, length in (("link2", l2), ("link4", l4)):  # 50 g slender bars (inertia.py)
        bar_mass = getattr(first, name).mass
        table[:, BODIES.index(name)] = np.stack([np.full(g, bar_mass), length / 2.0,
                                                 np.zeros(g), bar_mass * length**2 / 12.0], 1)
    # the shank: Winter's leg joined to the prosthesis frame, a bar along link 1 whose frame
    # sits at O, turned by pi + theta1 (inertia.combine, vectorised)
    shank_length = segments.shank_length
    leg_mass = WINTER_SHANK["mass_fraction"] * body_mass
    leg_com = -WINTER_SHANK["com_fraction"] * shank_length
    leg_inertia = leg_mass * (WINTER_SHANK["gyration_fraction"] * shank_length) ** 2
    frame_mass = PROSTHESIS_FRAME_MASS
    rotation = math.pi + theta1
    bx = np.cos(rotation) * l1 / 2.0
    by = -(shank_length + offset) + np.sin(rotation) * l1 / 2.0
    mass = leg_mass + frame_mass
    cx = frame_mass * bx / mass
    cy = (leg_mass * leg_com + frame_mass * by) / mass
    inertia = (leg_inertia + leg_mass * (cx**2 + (leg_com - cy) ** 2)
               + frame_mass * l1**2 / 12.0 + frame_mass * ((bx - cx) ** 2 + (by - cy) ** 2))
    table[:, BODIES.index("shank")] = np.stack([np.full(g, mass), cx, cy, inertia], 1)
    for name, body in (overrides or {}).items():
        table[:, BODIES.index(name)] = _row(body)
    return table


@njit(cache=True, inline="always")
def _ccross(a: complex, b: complex) -> float:  # pragma: no cover - compiled
    """z-component of a x b for planar vectors as complex numbers."""
    return a.real * b.imag - a.imag * b.real


@njit(cache=True, inline="always")
def _body(origin: complex, origin_acceleration: complex, unit: complex, rate: float,
          second_rate: float, row: np.ndarray, gravity: float
          ) -> tuple[complex, complex, float]:  # pragma: no cover - compiled
    """A body's CoM, the force its joints must supply ``m (a_G - g)`` and the moment about
    its CoM ``I alpha`` (before external loads)."""
    r = unit * complex(row[1], row[2])
    need = row[0] * (origin_acceleration + complex(-rate * rate, second_rate) * r
                     + complex(0.0, gravity))
    return origin + r, need, row[3] * second_rate


#: Floating-point freedoms of the kernel: fused multiply-add, reciprocals, reassociation,
#: signed zeros, approximate functions; never "no NaN" or "no inf", so a NaN still propagates.
_FASTMATH = {"contract", "arcp", "reassoc", "nsz", "afn"}


@njit(parallel=True, cache=True, error_model="numpy", fastmath=_FASTMATH)
def _kernel(geometry: np.ndarray, inertia: np.ndarray, reference: np.ndarray,
            legs: np.ndarray, inputs: np.ndarray, stroke: np.ndarray, velocity: np.ndarray,
            acceleration: np.ndarray, gravity: float, link4_rod: bool,
            out: np.ndarray) -> None:  # pragma: no cover - compiled
    """Fill ``out`` (G, n, k): the 21 unknowns (k = 21) or the actuator force alone (k = 1).

    ``geometry`` (G, 8) :data:`GEOMETRY_COLUMNS`; ``inertia`` (G, 7, 4); ``reference`` (G, 2)
    the ankle reference point in link 3's frame [m]; ``legs`` (2,) thigh and shank lengths
    [m]; ``inputs`` (n, 9): thigh angle, rate, second rate, knee flexion, rate, second rate
    [rad...], ground force x, y [N] and ground couple [N m] on the foot (zero where none);
    ``stroke``, ``velocity``, ``acceleration`` (G, n).
    """
    n_geometries, n = stroke.shape
    every = out.shape[2] == 21
    shank_length = legs[1]  # the thigh's length is in the knee's inputs
    for g in prange(n_geometries):
        l1, l2, l3, l4 = geometry[g, 0], geometry[g, 1], geometry[g, 2], geometry[g, 3]
        e1 = complex(math.cos(geometry[g, 4]), math.sin(geometry[g, 4]))
        o_down = shank_length + geometry[g, 5]
        s1, s2 = geometry[g, 6], geometry[g, 7]
        rx, ry = reference[g, 0], reference[g, 1]
        need = np.empty(7, dtype=np.complex128)
        com = np.empty(7, dtype=np.complex128)
        moment = np.empty(7)
        for j in range(n):
            length, v, a = stroke[g, j], velocity[g, j], acceleration[g, j]
            # -- linkage, closed form by the law of cosines --------------------------------
            c_ao = (l1 * l1 + length * length - l4 * l4) / (2.0 * l1 * length)
            c_aa = (l1 * l1 + l4 * l4 - length * length) / (2.0 * l1 * l4)
            c_bo = (l2 * l2 + length * length - l3 * l3) / (2.0 * l2 * length)
            c_gp = (l3 * l3 + length * length - l2 * l2) / (2.0 * l3 * length)
            e_ac = e1 * complex(c_ao, s1 * math.sqrt((1.0 - c_ao) * (1.0 + c_ao)))
            e4 = -e1 * complex(c_aa, -s1 * math.sqrt((1.0 - c_aa) * (1.0 + c_aa)))
            e2 = -e_ac * complex(c_bo, s2 * math.sqrt((1.0 - c_bo) * (1.0 + c_bo)))
            e3 = e_ac * complex(c_gp, -s2 * math.sqrt((1.0 - c_gp) * (1.0 + c_gp)))
            c2, sn2, c3, sn3 = e2.real, e2.imag, e3.real, e3.imag
            c4, sn4, cac, sac = e4.real, e4.imag, e_ac.real, e_ac.imag
            # -- rates (kinematics.angular_rates) -----------------------------------------
            cos_ac4 = cac * c4 + sac * sn4
            sin_4ac = sn4 * cac - c4 * sac
            sin_32 = sn3 * c2 - c3 * sn2
            w_ac = -v * cos_ac4 / (length * sin_4ac)
            px = v * cac - length * w_ac * sac
            py = v * sac + length * w_ac * cac
            w4 = (-px * sn4 + py * c4) / l4
            w2 = -(px * c3 + py * sn3) / (l2 * sin_32)
            bx, by = l2 * w2 * sn2, -l2 * w2 * c2
            w3 = (-(px - bx) * sn3 + (py - by) * c3) / l3
            radial = a - length * w_ac * w_ac
            tangential = 2.0 * v * w_ac
            kx = radial * cac - tangential * sac
            ky = radial * sac + tangential * cac
            al_ac = (-l4 * w4 * w4 - (kx * c4 + ky * sn4)) / (length * sin_4ac)
            ax_ = kx - length * al_ac * sac
            ay_ = ky + length * al_ac * cac
            al4 = (-ax_ * sn4 + ay_ * c4) / l4
            cos_23 = c2 * c3 + sn2 * sn3
            al2 = (l2 * w2 * w2 * cos_23 - l3 * w3 * w3 - (ax_ * c3 + ay_ * sn3)) / (l2 * sin_32)
            bax = l2 * al2 * sn2 + l2 * w2 * w2 * c2
            bay = -l2 * al2 * c2 + l2 * w2 * w2 * sn2
            al3 = (-(ax_ - bax) * sn3 + (ay_ - bay) * c3) / l3
            # -- the chain's motion (dynamics.chain_motion) -------------------------------
            w_t, al_t, w_s, al_s = inputs[j, 0], inputs[j, 1], inputs[j, 2], inputs[j, 3]
            u_t = complex(inputs[j, 4], inputs[j, 5])
            u_s = complex(inputs[j, 6], inputs[j, 7])
            knee_p = complex(inputs[j, 8], inputs[j, 9])
            knee_a = complex(inputs[j, 12], inputs[j, 13])
            spin = complex(-w_s * w_s, al_s)
            r = u_s * complex(0.0, -o_down)
            o_p, o_a = knee_p + r, knee_a + spin * r
            u_m = -u_s
            u1, u2, u_h = u_m * e1, u_s * e2, u_m * e_ac
            u4, u3 = u_m * e4, u_m * e3
            r = u1 * l1
            a_p, a_a = o_p + r, o_a + spin * r
            w_2, al_2 = w_s + w2, al_s + al2
            r = u2 * l2
            b_p, b_a = o_p + r, o_a + complex(-w_2 * w_2, al_2) * r
            w_4, al_4 = w_s + w4, al_s + al4
            r = u4 * l4
            p_p, p_a = a_p + r, a_a + complex(-w_4 * w_4, al_4) * r
            w_3, al_3 = w_s + w3, al_s + al3
            w_h, al_h = w_s + w_ac, al_s + al_ac
            # -- per body: the joints' requirements (newton_euler._requirements) -----------
            # BODIES: thigh, shank, link2, link4, link3, housing, rod (0 and 1 only for "all")
            if every:
                com[0], need[0], moment[0] = _body(0j, 0j, u_t, w_t, al_t, inertia[g, 0],
                                                   gravity)
                com[1], need[1], moment[1] = _body(knee_p, knee_a, u_s, w_s, al_s,
                                                   inertia[g, 1], gravity)
            com[2], need[2], moment[2] = _body(o_p, o_a, u2, w_2, al_2, inertia[g, 2], gravity)
            com[3], need[3], moment[3] = _body(a_p, a_a, u4, w_4, al_4, inertia[g, 3], gravity)
            com[4], need[4], moment[4] = _body(b_p, b_a, u3, w_3, al_3, inertia[g, 4], gravity)
            com[5], need[5], moment[5] = _body(o_p, o_a, u_h, w_h, al_h, inertia[g, 5], gravity)
            com[6], need[6], moment[6] = _body(p_p, p_a, u_h, w_h, al_h, inertia[g, 6], gravity)
            # the ground wrench on link 3 (stance samples; zero elsewhere)
            applied = complex(inputs[j, 14], inputs[j, 15])
            point = b_p + u3 * complex(rx, ry)
            need[4] = need[4] - applied
            moment[4] = moment[4] - _ccross(point - com[4], applied) - inputs[j, 16]
            # -- block elimination (newton_euler._solve_structured) -----------------------
            prismatic_moment = moment[6] + _ccross(com[6] - p_p, need[6])
            normal_force = -((moment[5] + _ccross(com[5] - o_p, need[5]))
                             + prismatic_moment) / length
            ob, pb = b_p - o_p, b_p - p_p
            t2 = moment[2] + _ccross(com[2] - o_p, need[2])
            t3 = moment[4] + _ccross(com[4] - p_p, need[4])
            det = -ob.real * pb.imag + ob.imag * pb.real
            f_b = complex(t2 * pb.real + ob.real * t3, ob.imag * t3 + pb.imag * t2) / det
            u = u_h
            axial_normal = normal_force * (1j * u)
            ap = p_p - a_p
            t4 = moment[3] + _ccross(com[3] - a_p, need[3])
            if not link4_rod:
                q = need[4] + need[6] - axial_normal - f_b
                actuator = (t4 + _ccross(ap, q)) / _ccross(ap, u)
                f_p = q - actuator * u
                f_rp = need[6] - actuator * u - axial_normal
                f_a = need[3] + f_p
            else:
                f_p = need[4] - f_b
                q = f_p + need[6] - axial_normal
                actuator = (t4 + _ccross(ap, q)) / _ccross(ap, u)
                f_rp = need[6] - actuator * u - axial_normal
                f_a = need[3] + f_p + f_rp
            if not every:
                out[g, j, 0] = actuator
                continue
            f_ho = need[5] + actuator * u + axial_normal
            f_o = need[2] + f_b
            f_knee = need[1] + f_o + f_a + f_ho
            knee_torque = (-_ccross(o_p - knee_p, f_o + f_ho) - _ccross(a_p - knee_p, f_a)
                           - (moment[1] + _ccross(com[1] - knee_p, need[1])))
            f_hip = need[0] + f_knee
            hip_torque = moment[0] + _ccross(com[0], need[0]) + _ccross(knee_p, f_knee) \
                - knee_torque
            row = out[g, j]
            row[0], row[1], row[2] = f_hip.real, f_hip.imag, hip_torque
            row[3], row[4], row[5] = f_knee.real, f_knee.imag, knee_torque
            row[6], row[7], row[8], row[9] = f_o.real, f_o.imag, f_a.real, f_a.imag
            row[10], row[11], row[12], row[13] = f_b.real, f_b.imag, f_p.real, f_p.imag
            row[14], row[15], row[16], row[17] = f_ho.real, f_ho.imag, f_rp.real, f_rp.imag
            row[18], row[19], row[20] = normal_force, prismatic_moment, actuator


def _per_geometry(values: ArrayLike, shape: tuple[int, int], name: str) -> Array:
    array = np.asarray(values, dtype=float)
    if array.ndim == 1:
        array = np.broadcast_to(array, shape)
    if array.shape != shape:
        raise DesignError(f"{name} must have shape (G, n) = {shape} or (n,), got {array.shape}")
    return np.ascontiguousarray(array)


def batched_inverse_dynamics(batch: GeometryBatch, inertia: ArrayLike, segments: LegSegments,
                             thigh: tuple[ArrayLike, ArrayLike, ArrayLike],
                             knee: tuple[ArrayLike, ArrayLike, ArrayLike],
                             stroke: tuple[ArrayLike, ArrayLike, ArrayLike], *,
                             ground_force: ArrayLike | None = None,
                             ground_couple: ArrayLike | None = None,
                             reference_point: ArrayLike | None = None,
                             gravity: float = GRAVITY,
                             rod_pivot: Literal["link3", "link4"] = "link3",
                             unknowns: Literal["actuator", "all"] = "actuator") -> Array:
    """Inverse dynamics of G geometries over n samples: the 21 unknowns or the actuator force.

    Parameters
    ----------
    batch : GeometryBatch
        The G geometries.
    inertia : array_like
        (G, 7, 4) from :func:`batched_inertia`, or (7, 4) for all.
    segments : LegSegments
        Thigh and shank lengths [m].
    thigh, knee : tuple of array_like
        The thigh's world angle and the knee flexion with their first two time derivatives,
        each (n,) [rad], [rad/s], [rad/s^2] (shared by all geometries).
    stroke : tuple of array_like
        Ball-screw length, velocity and acceleration, each (G, n) or (n,) [m], [m/s],
        [m/s^2]; every stroke within its geometry's range (not checked here: the caller's
        profiles are built inside it).
    ground_force, ground_couple : array_like, optional
        The ground's force on the foot, world (n, 2) [N], at ``reference_point``, and its
        couple (n,) [N m], counter-clockwise; zero where the foot is unloaded (as
        :func:`ankleopt.dynamics.ground_wrench`).
    reference_point : array_like, optional
        Where the ground force acts, in link 3's frame, (G, 2) or (2,) [m]; default the
        midpoint of link 3 of each geometry.
    gravity : float
        [m/s^2], along world -y.
    rod_pivot : {"link3", "link4"}
        The body the actuator rod is pinned to at P.
    unknowns : {"actuator", "all"}
        Return the actuator force (G, n) [N] or all 21 unknowns (G, n, 21), ordered as
        :data:`ankleopt.dynamics.UNKNOWNS`.

    Returns
    -------
    ndarray
    """
    g = len(batch)
    inputs_thigh = [np.asarray(v, dtype=float) for v in thigh]
    n = inputs_thigh[0].shape[0]
    hip, hip_rate, hip_second = inputs_thigh
    flexion, flexion_rate, flexion_second = (np.asarray(v, dtype=float) for v in knee)
    # what depends on the sample only (chain_motion's thigh and shank), once for all geometries
    u_t = np.exp(1j * hip)
    r = u_t * (-1j * segments.thigh_length)
    w_s, al_s = hip_rate - flexion_rate, hip_second - flexion_second
    columns = [hip_rate, hip_second, w_s, al_s, u_t.real, u_t.imag,
               np.cos(hip - flexion), np.sin(hip - flexion), r.real, r.imag,
               (1j * hip_rate * r).real, (1j * hip_rate * r).imag,
               ((-hip_rate**2 + 1j * hip_second) * r).real,
               ((-hip_rate**2 + 1j * hip_second) * r).imag]
    inputs = np.zeros((n, 17))
    for column, values in enumerate(columns):
        inputs[:, column] = values
    if ground_force is not None:
        inputs[:, 14:16] = np.asarray(ground_force, dtype=float)
    if ground_couple is not None:
        inputs[:, 16] = np.asarray(ground_couple, dtype=float)
    shape = (g, n)
    s, v, a = (_per_geometry(values, shape, name) for values, name in
               zip(stroke, ("stroke", "stroke velocity", "stroke acceleration"), strict=True))
    table = np.asarray(inertia, dtype=float)
    table = np.ascontiguousarray(np.broadcast_to(table, (g, len(BODIES), 4)))
    if reference_point is None:
        reference = np.stack([batch.column("link3_length") / 2.0, np.zeros(g)], axis=1)
    else:
        reference = np.ascontiguousarray(np.broadcast_to(
            np.asarray(reference_point, dtype=float), (g, 2)))
    if rod_pivot not in ("link3", "link4"):
        raise DesignError(f"rod_pivot must be 'link3' or 'link4', got {rod_pivot!r}")
    if unknowns not in ("actuator", "all"):
        raise DesignError(f"unknowns must be 'actuator' or 'all', got {unknowns!r}")
    out = np.empty((g, n, len(UNKNOWNS) if unknowns == "all" else 1))
    legs = np.array([segments.thigh_length, segments.shank_length])
    _kernel(np.ascontiguousarray(batch.table), table, reference, legs, inputs, s, v, a,
            float(gravity), rod_pivot == "link4", out)
    return out if unknowns == "all" else out[:, :, 0]


__all__ = ["GEOMETRY_COLUMNS", "INERTIA_COLUMNS", "GeometryBatch", "batched_inertia",
           "batched_inverse_dynamics"]
