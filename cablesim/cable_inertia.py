"""The rod model of a cable's inertia (and optionally weight), realised in MuJoCo.

Each cable i is a uniform rod of mass per length ρ [kg/m] from the fixed anchor A_i to the platform
attachment B_i; its point at arc length s moves with (s/L_i) v_Bi (seed paper 002, eq. 22, taken
over the whole rod). With L_i = |B_i − A_i|, ŝ_i = (B_i − A_i)/L_i, L̇_i = ŝ_i · v_Bi:

    T_i = ∫₀^L ½ ρ (s/L)² |v_Bi|² ds = ½ m_i |v_Bi|²,     m_i = ρ L_i / 3,

a point mass at B_i whose mass follows the pose. Lagrange's equations of T_i in the coordinates of
B_i (∇_B m_i = (ρ/3) ŝ_i, ṁ_i = (ρ/3) L̇_i) give the rod's force on the platform at B_i

    F_i = −m_i a_Bi − (ρ/3) (L̇_i v_Bi − ½ |v_Bi|² ŝ_i)                       [N]

and, with the weight, V_i = −ρ L_i g⃗ · (A_i + B_i)/2 (= ρ g L_i (z_A + z_B)/2 for g⃗ = −g ẑ, datum
at the world origin) adds F_w,i = −∇_B V_i = ρ [(g⃗ · (A_i + B_i)/2) ŝ_i + (L_i/2) g⃗]. The rod pulls
the platform with −τ_i ŝ_i besides, τ_i being the tension the actuator applies at A_i.

Realisation in MuJoCo:

- ``−m_i a_Bi`` — exactly, by the inertia of a point-mass body ``cable_mass_<i>`` welded to the
  platform at B_i (no inertia about its own centre). MuJoCo cannot make a body's mass depend on the
  state, so :meth:`CableInertia.apply` writes m_i = ρ L_i / 3 into ``model.body_mass`` before each
  step; the composite inertia is rebuilt from ``body_mass`` at every forward pass, so no
  ``mj_setConst`` is needed (it only refreshes constants used by constraints and scaling, and this
  model has none). The carriers have ``gravcomp = 1``: MuJoCo's weight of m_i (which is not the
  rod's weight) is cancelled.
- the velocity terms (and F_w,i when ``include_weight``) — as a Cartesian force on the carrier
  (``data.xfrc_applied``, world frame, at the carrier's centre of mass = B_i). The carriers belong
  to this model, so writing their rows never clobbers forces other code applies to the platform.

Residual: m_i and the applied forces are held over RK4's four stages of a step. They are
evaluated at the predicted mid-step state (qpos + ½dt·qvel, qvel + ½dt·qacc), so the hold is
second order in dt; everything else is exact. Measured against :mod:`cablesim.analytic.kntu` at
dt = 1 ms (tests/test_kntu_cdrpm.py): a 0.5 s tumbling fall (v up to 5 m/s, ω ≈ 1 rad/s) ends
4e-10 m / 8.5e-9 rad off (a quarter of that at dt/2), a free fall from rest 2.5e-10 m, 2 s of
tension-driven motion ≤ 1.3e-10 m / 2.4e-8 rad (the latter RK4's own error: massless cables give
the same). Evaluated at the start of the step instead, the hold is first order (1.2e-6 m /
1.6e-5 rad in the tumbling fall); without the velocity forces the fall misses by 1.5e-4 m.
:meth:`CableInertia.apply` costs ~25 µs per call (8 cables).

Order of calls: :meth:`CableInertia.apply` must run before the position stage of the step
(``mj_step``, or before ``mj_step1`` / ``mj_fwdPosition`` when stepping in parts): the carrier
masses enter the composite inertia there. Applied between ``mj_step1`` and the acceleration stage,
RK4's first stage sees the previous masses and the residual grows to ~8e-6 m / 3e-6 rad.

Tension at the platform end: the force on the platform at B_i is F_B,i = −τ_i ŝ_i + F_i (+ F_w,i),
not along ŝ_i in general (the rod is rigid in this model); its axial part −ŝ_i · F_B,i is the
tension at the platform end. It equals the actuator tension τ_i only for massless cables; under
fast motion it can even be negative (the rod pushes). :meth:`CableInertia.platform_end_forces`
returns both.

Requirements on the MJCF: a free joint ``platform_free``; tendons ``cable_1..m``, each a straight
``anchor_i → attachment_i`` with the anchor on the world body and the attachment on the platform;
bodies ``cable_mass_1..m`` welded to the platform at the attachments, with ``gravcomp="1"``.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from cablesim.exceptions import ModelError

__all__ = ["CableInertia"]

# A carrier must sit on its attachment point: the point mass has to be at B_i. 1e-9 m is far below
# any modelling tolerance and far above the rounding of positions written with ~15 digits.
_CARRIER_OFFSET_TOLERANCE = 1e-9


def _numeric(model: mujoco.MjModel, name: str) -> float | None:
    for k in range(model.nnumeric):
        if mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_NUMERIC, k) == name:
            return float(model.numeric_data[model.numeric_adr[k]])
    return None


class CableInertia:
    """Point masses ρL_i/3 at the attachments plus the Lagrangian's velocity terms.

    Args:
        model: an MJCF model following docs/robot-conventions.md with the carriers described in
            the module docstring.
        density: ρ [kg/m]; ``None`` reads the model's ``cablesim_cable_density``.
        include_weight: apply the rods' weight (the paper neglects it).

    Raises:
        ModelError: the model lacks a required element or the density.
    """

    def __init__(
        self, model: mujoco.MjModel, density: float | None = 0.007, include_weight: bool = False
    ) -> None:
        if density is None:
            density = _numeric(model, "cablesim_cable_density")
            if density is None:
                raise ModelError("no density given and no <numeric> cablesim_cable_density")
        if not density >= 0.0:
            raise ModelError(f"cable density must be >= 0 kg/m, got {density}")
        self.density = float(density)
        """ρ [kg/m]"""
        self.include_weight = bool(include_weight)

        try:
            joint = model.joint("platform_free")
        except KeyError as err:
            raise ModelError("CableInertia needs a free joint 'platform_free'") from err
        if joint.type[0] != mujoco.mjtJoint.mjJNT_FREE:
            raise ModelError("'platform_free' must be a free joint")
        self._qadr = int(joint.qposadr[0])
        self._dadr = int(joint.dofadr[0])
        platform = int(joint.bodyid[0])

        anchors, attachments, carriers = [], [], []
        i = 1
        while mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, f"cable_{i}") >= 0:
            tid = model.tendon(f"cable_{i}").id
            adr, num = int(model.tendon_adr[tid]), int(model.tendon_num[tid])
            if num != 2 or any(
                model.wrap_type[adr + k] != mujoco.mjtWrap.mjWRAP_SITE for k in range(2)
            ):
                raise ModelError(
                    f"cable_{i} must be a straight tendon anchor_{i} -> attachment_{i}"
                )
            a_site, b_site = int(model.wrap_objid[adr]), int(model.wrap_objid[adr + 1])
            if model.site_bodyid[a_site] != 0:
                raise ModelError(f"cable_{i}: the first site must be on the world body")
            if model.body_weldid[model.site_bodyid[b_site]] != model.body_weldid[platform]:
                raise ModelError(f"cable_{i}: the second site must be on the platform")
            try:
                carrier = model.body(f"cable_mass_{i}").id
            except KeyError as err:
                raise ModelError(f"CableInertia needs a body 'cable_mass_{i}' at B_{i}") from err
            if model.body_weldid[carrier] != model.body_weldid[platform]:
                raise ModelError(f"cable_mass_{i} must be welded to the platform")
            if model.body_gravcomp[carrier] != 1.0:
                raise ModelError(f"cable_mass_{i} needs gravcomp=1 (its weight is not the rod's)")
            anchors.append(a_site)
            attachments.append(b_site)
            carriers.append(carrier)
            i += 1
        if not anchors:
            raise ModelError("CableInertia found no tendon 'cable_1'")
        self.n_cables = len(anchors)

        # Geometry from a scratch forward pass: anchors in the world, attachments in the frame of
        # the platform body (whose origin and orientation are those of the free joint).
        scratch = mujoco.MjData(model)
        mujoco.mj_kinematics(model, scratch)
        Rp = scratch.xmat[platform].reshape(3, 3)
        xp = scratch.xpos[platform]
        self._A = scratch.site_xpos[anchors].copy()
        self._b = (scratch.site_xpos[attachments] - xp) @ Rp
        carrier_pos = scratch.xipos[carriers]
        offset = np.abs(carrier_pos - scratch.site_xpos[attachments]).max()
        if offset > _CARRIER_OFFSET_TOLERANCE:
            raise ModelError(f"cable_mass bodies must sit on the attachments (off by {offset} m)")
        self._carriers = np.array(carriers)
        # consecutive carrier bodies (the usual MJCF order) are written through a slice, which
        # writes the same rows as the index array without numpy's fancy-indexing cost
        first = carriers[0]
        consecutive = carriers == list(range(first, first + len(carriers)))
        self._rows: slice | np.ndarray = (
            slice(first, first + len(carriers)) if consecutive else self._carriers
        )

        # work arrays (apply runs every control step)
        n = self.n_cables
        self._R9 = np.zeros(9)
        self._R = self._R9.reshape(3, 3)
        self._E = np.zeros((n, 3))
        self._d = np.zeros((n, 3))
        self._vB = np.zeros((n, 3))
        self._W = np.zeros((3, 3))
        self._qmid = np.zeros(7)
        self._quat_mid = self._qmid[3:7]  # a view: mju_quatIntegrate writes in place
        self._vmid = np.zeros(6)
        self.length = np.zeros(n)
        """L_i at the last :meth:`apply` [m], shape (m,)"""
        self.mass = np.zeros(n)
        """carrier masses m_i = ρ L_i / 3 written at the last :meth:`apply` [kg], shape (m,)"""
        self.force = np.zeros((n, 3))
        """force applied at B_i at the last :meth:`apply` (velocity terms and weight) [N], (m, 3)"""

    def _geometry(self, qpos: np.ndarray, qvel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(ŝ (m, 3), ω world (3,)) for the free joint's qpos (7,) and qvel (6,); fills
        self._E, self._d (B_i − A_i) and self.length."""
        mujoco.mju_quat2Mat(self._R9, qpos[3:7])
        np.matmul(self._b, self._R.T, out=self._E)
        np.add(self._E, qpos[0:3], out=self._d)  # B_i
        self._d -= self._A
        np.sqrt((self._d * self._d).sum(axis=1), out=self.length)
        unit = self._d / self.length[:, None]
        # the free joint's angular velocity is in the body frame
        w = self._R @ qvel[3:6]
        return unit, w

    def _attachment_velocity(self, v: np.ndarray, w: np.ndarray) -> np.ndarray:
        W = self._W
        W[0, 1], W[0, 2], W[1, 2] = w[2], -w[1], w[0]  # [ω]×ᵀ
        W[1, 0], W[2, 0], W[2, 1] = -w[2], w[1], -w[0]
        np.matmul(self._E, W, out=self._vB)  # ω × E_i
        self._vB += v
        return self._vB

    def kernel_params(self) -> dict[str, Any]:
        """What a compiled kernel of :meth:`apply` needs (copies): ``anchors`` A_i [m] (m, 3)
        in the world, ``attachments`` b_i [m] (m, 3) in the platform body's frame, ``carriers``
        (the ``cable_mass_i`` body ids, int64, (m,)), the free joint's ``qpos_adr`` and
        ``dof_adr``, ``density`` ρ [kg/m] and ``include_weight``."""
        return {
            "anchors": np.ascontiguousarray(self._A, dtype=np.float64).copy(),
            "attachments": np.ascontiguousarray(self._b, dtype=np.float64).copy(),
            "carriers": np.ascontiguousarray(self._carriers, dtype=np.int64).copy(),
            "qpos_adr": int(self._qadr),
            "dof_adr": int(self._dadr),
            "density": float(self.density),
            "include_weight": bool(self.include_weight),
        }

    def apply(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Write the carrier masses and forces for the coming step (call before ``mj_step``, or
        before ``mj_step1`` / ``mj_fwdPosition``).

        They are evaluated at the predicted mid-step state (qpos + ½dt·qvel, qvel + ½dt·qacc),
        which makes the hold over the step second order; ``qacc`` is that of the last forward
        pass (after ``mj_step``: the previous step's), whose lag only enters at O(dt²).
        """
        h = 0.5 * model.opt.timestep
        a, d = self._qadr, self._dadr
        qm, vm = self._qmid, self._vmid
        qm[:] = data.qpos[a : a + 7]
        vm[:] = data.qvel[d : d + 6]
        qm[0:3] += h * vm[0:3]
        mujoco.mju_quatIntegrate(self._quat_mid, vm[3:6], h)
        vm += h * data.qacc[d : d + 6]
        unit, w = self._geometry(qm, vm)
        vB = self._attachment_velocity(vm[0:3], w)
        k = self.density / 3.0
        np.multiply(self.length, k, out=self.mass)
        rows = self._rows
        model.body_mass[rows] = self.mass
        Ldot = (unit * vB).sum(axis=1)
        vB2 = (vB * vB).sum(axis=1)
        F = self.force
        np.multiply(Ldot[:, None], vB, out=F)
        F -= (0.5 * vB2)[:, None] * unit
        F *= -k
        if self.include_weight:
            g = model.opt.gravity
            mid = 0.5 * ((2.0 * self._A + self._d) @ g)  # (A_i + B_i)/2 · g⃗
            F += self.density * (mid[:, None] * unit + (0.5 * self.length)[:, None] * g)
        xfrc = data.xfrc_applied
        xfrc[rows, :3] = F
        xfrc[rows, 3:] = 0.0

    def clear(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        """Make the cables massless again: zero carrier masses and forces."""
        model.body_mass[self._carriers] = 0.0
        data.xfrc_applied[self._carriers] = 0.0
        self.mass[:] = 0.0
        self.force[:] = 0.0

    def platform_end_forces(
        self, model: mujoco.MjModel, data: mujoco.MjData, tension: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Force of each cable on the platform at B_i, and the tension at the platform end.

        Uses ``qpos``, ``qvel`` and ``qacc``: call after ``mj_forward`` (after ``mj_step`` the
        acceleration belongs to the start of the step). ``tension`` is the actuator tension τ [N],
        shape (m,).

        Returns:
            F_B [N], shape (m, 3), world frame; platform-end tension −ŝ_i · F_B,i [N], shape (m,).
        """
        d, a = self._dadr, self._qadr
        unit, w = self._geometry(data.qpos[a : a + 7], data.qvel[d : d + 6])
        vB = self._attachment_velocity(data.qvel[d : d + 3], w).copy()
        k = self.density / 3.0
        # a_B = a + α × E + ω × (ω × E); the free joint's angular acceleration is in the body frame
        alpha = self._R @ data.qacc[d + 3 : d + 6]
        aB = (
            data.qacc[d : d + 3] + np.cross(alpha, self._E) + np.cross(w, vB - data.qvel[d : d + 3])
        )
        Ldot = (unit * vB).sum(axis=1)
        vB2 = (vB * vB).sum(axis=1)
        F = -np.asarray(tension, dtype=float)[:, None] * unit
        F -= (k * self.length)[:, None] * aB
        F -= k * (Ldot[:, None] * vB - (0.5 * vB2)[:, None] * unit)
        if self.include_weight:
            g = model.opt.gravity
            mid = 0.5 * ((2.0 * self._A + self._d) @ g)
            F += self.density * (mid[:, None] * unit + (0.5 * self.length)[:, None] * g)
        return F, -(unit * F).sum(axis=1)
