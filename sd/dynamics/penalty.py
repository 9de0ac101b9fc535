r"""The paper's rigidity scheme: a fiber as free spheres held together, beside the exact
rigid-body constraint of :mod:`sd.bodies.rigid` (``sd.simulate(..., rigidity="paper")``).

What the paper says (section 2, the paragraph after eq 7)::

    "we have considered attractive force between two spheres of a fiber particle if their
    velocities are in opposite directions but repulsive when their velocities are such that
    they would cause to move towards each other. [...] To restrict the rotation of
    individual particles of a fiber we also added restoring torque in the next time step if
    the angular velocity of the sphere deviated from zero. The value of the restoring torque
    was equal to the torque experienced by the individual sphere of a fiber in the previous
    time step. [...] we used correction scheme at the end of each time step. [...] If the
    slopes for all the adjoining spheres are not equal then based on the first and last
    sphere we calculate the required slope for positioning the rest of the spheres. Once the
    slope is known we position each sphere based on the position of the first sphere so that
    the centre-to-centre separation between two adjacent spheres is always 2a."

with eq 7, F_αβ = F0 τ e^{−τε}/(1 − e^{−τε}) e_αβ (ε the surface gap; F0 = 0.01, τ = 100
in the caption of Fig. 8, forces in units of 6πηaU).

One step n, t → t + h (units a = μ = 1; forces in 6πμa·U_ref as :class:`sd.Repulsion`,
:attr:`sd.System.force_unit`):

1. Sphere centres from each fiber's centroid and angle: a straight chain at spacing s (2a).
2. Loads on every sphere:

   * adjoining spheres α, β = α + 1 of a fiber (the only intra-fiber pairs within reach of
     eq 7: the next ones sit 2a apart, where e^{−2τ} ≈ 1e-87) push each other along e_αβ
     (unit vector from β to α) with

         F_αβ = σ_αβ F0 τ e^{−τε}/(1 − e^{−τε}) e_αβ,    ε = max(r_αβ − 2, ε_floor),

     σ = +1 (repulsive) if the pair approached in step n − 1, (U_β − U_α)·e_βα < 0,
     σ = −1 (attractive) if it separated, σ = 0 in the first step (no velocities yet);
   * a restoring torque T_i on every sphere of a fiber, after ``torque`` (below);
   * the fiber's external force, shared equally by its spheres; its external torque as a
     couple of forces normal to its axis; the inter-body repulsion (``System.repulsion``,
     spheres of different bodies, evaluated at every stage as in the exact scheme).

3. The solver's mobility problem with every sphere a body of its own (the same far field,
   lubrication, walls, Ewald sums) gives the sphere velocities U_i and spins ω_i.
4. The sphere centres advance (Euler: x + hU; RK4: four stages, the loads of 2 held fixed
   over the step); the fiber keeps no angle of its own.
5. Straight-line correction: e = (x_last − x_first)/|x_last − x_first| and
   x_k = x_first + k s e.  The fiber's centroid and angle reported in the trajectory are
   those of the re-placed chain (the angle continued from the previous one), so a
   trajectory reads exactly like one of the exact scheme.

Restoring torque (``PaperRigidity.torque``), ω_i^{n−1} the spin of sphere i in step n − 1
(the step-averaged spin for RK4), 8π = 8πμa³ the rotational resistance of a lone sphere:

* ``"hold"``: T_i^n = T_i^{n−1} − 8π ω_i^{n−1}.  Our reading of "the torque
  experienced in the previous time step": the torque that held the sphere then (which the
  fluid balanced), corrected by the viscous torque of the spin it still had.  Its fixed
  point is ω_i = 0, the paper's stated aim.  The torques of one fiber do not sum to zero:
  they are an external torque on the fiber, which (measured, ``rigidity_scheme`` case)
  stops a tumbling fiber in simple shear.
* ``"drag"``: T_i^n = −8π ω_i^{n−1}, the most literal reading (the viscous torque a sphere
  spinning at ω experiences, applied once); it halves the spin rather than removing it.
* ``"internal"`` (default): ``"hold"`` with each fiber's torques shifted to sum to zero,
  as internal torques must (Newton's third law).  Not in the paper's words, but the only
  reading under which its fibers tumble as its Figs 3–4 show, so the default.
* ``"none"``: no restoring torque; the spheres spin freely.

What the paper leaves open, and what is chosen here:

* ε at contact: after every correction ε = 0, where eq 7 is infinite; it is evaluated at
  ``gap_floor`` (default 1e-3: F ≈ F0/ε_floor = 10 force units, above the largest tension
  in a rigid fiber in unit shear, 0.9 / 2.1 / 5.0 units for a_r = 2 / 4 / 8, so that the
  force can do what the paper asks of it, keep the spheres attached).  With lubrication the
  squeeze film at contact (resistance ∝ 1/ε_lub) carries the force: the spheres barely move
  and the fiber's stresslet barely changes (measured: period and ⟨S_xy⟩ change < 1e-4
  between ε_floor = 1e-2 and 1e-4).  Without lubrication the force switches sign every
  step (it overshoots), the chain chatters (stretch ≈ 4h before the correction) and the
  stresslet alternates by ~±2Fa from step to step.
* "velocities in opposite directions": the relative velocity along the line of centres (the
  absolute directions depend on the frame), of the previous step (those of this step are
  unknown until its loads are fixed).
* The correction is applied after every step.  For n ≥ 3 spheres the slopes of adjoining
  pairs are never equal in floating point, so this is the paper's rule; for n = 2 the
  paper's test could never fire, and the stated aim ("always 2a") is applied instead.
* Time integration: the paper integrates eq 8 with an unnamed scheme; "euler" and "rk4"
  are offered (the lagged loads make the scheme first order in h either way).
* The fiber's angular velocity in the trajectory is the least-squares rotation rate of its
  spheres about their centroid, from the step's first-stage velocities.
* In a wall cell the wall torque is taken about the mean x of the spheres, not of the body
  centroids (the same for one fiber, or for fibers of equal length).

Measured (``rigidity_scheme`` case, one fiber in unbounded unit shear with lubrication):

* ``"hold"`` stops the fiber (a_r = 2, 4, 8 stall near θ ≈ 0.24, 0.16, 0.11): the torques
  are an external torque on the fiber.  With ``"internal"``/``"none"`` the fiber tumbles,
  but the period differs from the exact constraint's by several % (+6.7 % at a_r = 2,
  +6.6 % / +9.8 % at a_r = 4) and the deviation does not shrink with Δt: it is the model's.
  It shrinks only as the lubrication floor ε of the touching spheres goes to zero, as
  ≈ 0.9/ln(1/ε): the free spheres carry no transverse constraint force, and only the
  tangential lubrication (resistance ∝ ln(1/ε)) opposes their sliding.
* Use Euler.  RK4 evaluates its stages at chains the correction has not yet closed (gaps
  ~h²), where that lubrication is much weaker, and converges to Euler's limit only slowly
  (a_r = 4: −5.5 % at h = 0.1, +0.3 % at 0.05, +3.3 % at 0.025 against Euler's +6.6 %).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, replace

import numpy as np

from sd.bodies.system import Sphere, System
from sd.dynamics.forces import Repulsion, repulsion_forces
from sd.dynamics.linalg import blas_threads
from sd.dynamics.solver import State, solve_at
from sd.dynamics.stepping import Cursor, Stepper
from sd.dynamics.trajectory import RunState

__all__ = ["RIGIDITY", "TORQUES", "PAPER_METHODS", "PaperRigidity", "PaperScheme", "Lagged",
           "StepResult", "resolve_rigidity", "PaperStepper"]

#: The values ``sd.simulate(..., rigidity=...)`` accepts as text.
RIGIDITY = ("exact", "paper")
#: Readings of the paper's restoring torque (module docstring).
TORQUES = ("hold", "drag", "internal", "none")
#: Time-integration methods of the paper's scheme.
PAPER_METHODS = ("euler", "rk4")
_ROT = 8.0 * math.pi  # rotational resistance 8πμa³ of a lone sphere


@dataclass(frozen=True)
class PaperRigidity:
    """Parameters of the paper's rigidity scheme (module docstring).

    ``F0`` (≥ 0; 0 switches the intra-fiber force off) and ``tau`` (> 0): eq 7 with the
    paper's values (Fig. 8), F0 in units of 6πμa·U_ref.  ``gap_floor`` (> 0): the surface
    gap at which eq 7 is evaluated for touching spheres (the paper gives none).
    ``torque``: the reading of the restoring torque, one of :data:`TORQUES`.
    """

    F0: float = 0.01
    tau: float = 100.0
    gap_floor: float = 1e-3
    torque: str = "internal"

    def __post_init__(self) -> None:
        for name, low, strict in (("F0", 0.0, False), ("tau", 0.0, True),
                                  ("gap_floor", 0.0, True)):
            v = getattr(self, name)
            ok = (not isinstance(v, bool) and isinstance(v, (int, float, np.floating))
                  and math.isfinite(v) and (v > low if strict else v >= low))
            if not ok:
                word = ">" if strict else ">="
                raise ValueError(f"PaperRigidity.{name} must be a finite number {word} {low:g}, "
                                 f"got {v!r}")
            object.__setattr__(self, name, float(v))
        if self.torque not in TORQUES:
            raise ValueError(f"PaperRigidity.torque must be one of {TORQUES}, got "
                             f"{self.torque!r}")

    @property
    def tag(self) -> str:
        """The parameters as one line (recorded in checkpoints; a resume must match it)."""
        return (f"paper(F0={self.F0!r}, tau={self.tau!r}, gap_floor={self.gap_floor!r}, "
                f"torque={self.torque!r})")


def resolve_rigidity(rigidity: object) -> PaperRigidity | None:
    """``rigidity`` of :func:`sd.simulate` as parameters: None for the exact constraint."""
    if isinstance(rigidity, PaperRigidity):
        return rigidity
    if isinstance(rigidity, str) and rigidity in RIGIDITY:
        return None if rigidity == "exact" else PaperRigidity()
    raise ValueError(f"rigidity must be one of {RIGIDITY} or an sd.PaperRigidity, got "
                     f"{rigidity!r}")


@dataclass
class Lagged:
    """What step n takes from step n − 1: per-sphere step velocities (N, 2), spins (N,)
    and the restoring torques it applied (N,)."""

    velocity: np.ndarray
    spin: np.ndarray
    torque: np.ndarray


@dataclass
class StepResult:
    """One step of :class:`PaperScheme`: the corrected configuration, the lagged state for
    the next step, the first-stage solve and how far the chains strayed before correction."""

    centers: np.ndarray  #: (n_bodies, 2) after the correction
    angles: np.ndarray  #: (n_bodies,)
    lagged: Lagged
    state: State  #: the free-sphere solve at the start of the step
    body_omega: np.ndarray  #: (n_bodies,) at the start of the step
    stretch: float  #: max |r − s| of adjoining spheres before the correction
    bend: float  #: max angle (rad) between successive pair directions before it
    spin: float  #: max |ω_i| of the spheres of chains at the start of the step


class PaperScheme:
    """The paper's scheme for ``system``: steps (centroids, angles) as free spheres.

    Every sphere of ``system`` becomes a body of its own in a copy of the system (same
    flow, box or walls and solver settings); fibers of n ≥ 2 spheres ("chains") get the
    intra-fiber forces, the restoring torques and the straight-line correction.
    """

    def __init__(self, system: System, params: PaperRigidity, lubrication: bool) -> None:
        self.system = system
        self.params = params
        self.lubrication = bool(lubrication)
        x = system.sphere_positions()
        self.n = x.shape[0]
        self.body = system.body_of_sphere()
        self.members = [np.flatnonzero(self.body == b) for b in range(system.n_bodies)]
        counts = [f.n_spheres for f in system.fibers]
        starts = np.concatenate([[0], np.cumsum(counts)]).astype(int)
        self.fiber_range = [(int(starts[k]), int(starts[k + 1])) for k in range(len(counts))]
        self.chains = [k for k, c in enumerate(counts) if c >= 2]
        self.pairs = np.array([(i, i + 1) for k in self.chains
                               for i in range(*self.fiber_range[k])[:-1]],
                              dtype=np.int64).reshape(-1, 2)
        self.in_chain = np.zeros(self.n, dtype=bool)
        for k in self.chains:
            self.in_chain[slice(*self.fiber_range[k])] = True
        self.law = Repulsion(F0=params.F0, tau=params.tau) if params.F0 > 0 else None
        # the free-sphere copy: touching spheres of a fiber are now different bodies, so the
        # overlap check must allow contact (min_gap 0); overlaps between different original
        # bodies are checked on the original system after every step
        self.free = replace(
            system, fibers=(), spheres=tuple(Sphere(center=(float(p[0]), float(p[1])))
                                             for p in x),
            min_gap=0.0, repulsion=None, body_correction="none")
        n_all = self.n + system.boundary.n_prescribed_spheres
        self._threads = (6 if system.monolayer else 11) * n_all

    # -- loads ----------------------------------------------------------------------------
    def frozen_loads(self, x: np.ndarray, centers: np.ndarray,
                     lagged: Lagged | None) -> tuple[np.ndarray, np.ndarray]:
        """The loads held over a step (N, 3) = (Fx, Fy, Tz) and the restoring torques (N,).

        External forces/torques of the bodies, the intra-fiber forces of eq 7 and the
        restoring torques (module docstring); the inter-body repulsion is added per stage.
        """
        sys_ = self.system
        out = np.zeros((self.n, 3))
        ext = sys_.external_loads()
        for b, idx in enumerate(self.members):
            out[idx, :2] += ext[b, :2] / idx.size
            if idx.size == 1:
                out[idx, 2] += ext[b, 2]
            elif ext[b, 2] != 0.0:
                # a couple of forces normal to the axis: Σ f_k = 0, Σ d_k × f_k = T
                d = x[idx, :2] - centers[b]
                out[idx, 0] += -ext[b, 2] * d[:, 1] / np.sum(d**2)
                out[idx, 1] += ext[b, 2] * d[:, 0] / np.sum(d**2)
        torque = np.zeros(self.n)
        if lagged is None:  # first step: no velocities yet, so no sign and no spin
            return out, torque
        if self.law is not None and len(self.pairs):
            i, j = self.pairs[:, 0], self.pairs[:, 1]
            d = x[j, :2] - x[i, :2]  # from i to j
            r = np.sqrt((d**2).sum(1))
            e = d / r[:, None]
            vn = np.einsum("ij,ij->i", lagged.velocity[j] - lagged.velocity[i], e)
            sign = -np.sign(vn)  # separating (vn > 0): attractive; approaching: repulsive
            gap = np.maximum(r - 2.0, self.params.gap_floor)
            f = (sign * self.law.magnitude(gap, sys_.force_unit))[:, None] * e
            np.add.at(out[:, :2], j, f)  # repulsive pushes j along +e (away from i)
            np.add.at(out[:, :2], i, -f)
        mode = self.params.torque
        if mode in ("hold", "internal"):
            torque = lagged.torque - _ROT * lagged.spin
        elif mode == "drag":
            torque = -_ROT * lagged.spin
        torque = np.where(self.in_chain, torque, 0.0)
        if mode == "internal":
            for k in self.chains:
                s = slice(*self.fiber_range[k])
                torque[s] -= torque[s].mean()
        out[:, 2] += torque
        return out, torque

    def _solve(self, x: np.ndarray, frozen: np.ndarray, t: float) -> State:
        """The free-sphere solve at sphere centres ``x`` (N, 3) with loads ``frozen``."""
        loads = frozen.copy()
        sys_ = self.system
        if sys_.repulsion is not None:
            cell = None if sys_.cell is None else sys_.cell[:2]
            loads[:, :2] += repulsion_forces(x, self.body, sys_.repulsion, sys_.force_unit,
                                             cell, sys_.boundary.repulsion_planes(),
                                             shear=sys_.strain_offset(t))
        with blas_threads(self._threads):
            # solve_at is the solver's own path (solve_configuration minus the overlap
            # check, which would refuse the touching spheres of a fiber as free bodies)
            st = solve_at(self.free, x, x[:, :2].copy(), np.arange(self.n),
                           self.lubrication, "auto", float(t), loads)
        if not (np.all(np.isfinite(st.sphere_velocity)) and np.all(np.isfinite(st.sphere_omega))):
            raise FloatingPointError("the free-sphere solve returned non-finite velocities")
        return st

    def body_omega(self, x: np.ndarray, st: State) -> np.ndarray:
        """Angular velocity of each body (n_bodies,): a chain's least-squares rotation rate
        Σ d×U / Σ|d|² about its centroid; a one-sphere body's spin."""
        om = np.empty(self.system.n_bodies)
        for b, idx in enumerate(self.members):
            if idx.size == 1:
                om[b] = st.sphere_omega[idx[0]]
                continue
            d = x[idx, :2] - x[idx, :2].mean(0)
            u = st.sphere_velocity[idx]
            om[b] = float(np.sum(d[:, 0] * u[:, 1] - d[:, 1] * u[:, 0]) / np.sum(d**2))
        return om

    def observe(self, centers: np.ndarray, angles: np.ndarray, t: float,
                lagged: Lagged | None) -> tuple[State, np.ndarray]:
        """The solve a step from this configuration would start with, and the body Ω."""
        x = self.system.sphere_positions(centers, angles)
        frozen, _ = self.frozen_loads(x, centers, lagged)
        st = self._solve(x, frozen, t)
        return st, self.body_omega(x, st)

    # -- one step -------------------------------------------------------------------------
    def step(self, centers: np.ndarray, angles: np.ndarray, t: float, h: float,
             method: str, lagged: Lagged | None) -> StepResult:
        """Advance (centroids, angles) by one step ``h`` (module docstring, steps 1–5)."""
        x = self.system.sphere_positions(centers, angles)
        frozen, torque = self.frozen_loads(x, centers, lagged)
        st = self._solve(x, frozen, t)
        k1u, k1w = st.sphere_velocity, st.sphere_omega
        if method == "euler":
            u, w = k1u, k1w
        elif method == "rk4":
            def stage(k: np.ndarray, frac: float) -> State:
                y = x.copy()
                y[:, :2] += frac * h * k
                return self._solve(y, frozen, t + frac * h)
            s2 = stage(k1u, 0.5)
            s3 = stage(s2.sphere_velocity, 0.5)
            s4 = stage(s3.sphere_velocity, 1.0)
            u = (k1u + 2 * s2.sphere_velocity + 2 * s3.sphere_velocity + s4.sphere_velocity) / 6
            w = (k1w + 2 * s2.sphere_omega + 2 * s3.sphere_omega + s4.sphere_omega) / 6
        else:
            raise ValueError(f"method must be one of {PAPER_METHODS} with rigidity='paper', "
                             f"got {method!r}")
        y = x[:, :2] + h * u
        c_new = np.empty_like(np.asarray(centers, dtype=float))
        a_new = np.array(angles, dtype=float)
        stretch = bend = 0.0
        for b, idx in enumerate(self.members):
            if idx.size == 1:  # a free sphere or a one-sphere fiber: no correction
                c_new[b] = y[idx[0]]
                a_new[b] = angles[b] + h * w[idx[0]]
                continue
            seg = np.diff(y[idx], axis=0)
            s = self.system.fibers[b].spacing
            stretch = max(stretch, float(np.abs(np.sqrt((seg**2).sum(1)) - s).max()))
            phi = np.arctan2(seg[:, 1], seg[:, 0])
            if phi.size > 1:
                bend = max(bend, float(np.abs(np.angle(np.exp(1j * np.diff(phi)))).max()))
            # the correction: direction first → last sphere, re-placed from the first one
            e = y[idx[-1]] - y[idx[0]]
            e = e / math.hypot(e[0], e[1])
            c_new[b] = y[idx[0]] + 0.5 * (idx.size - 1) * s * e
            a_new[b] = angles[b] + math.remainder(math.atan2(e[1], e[0]) - angles[b],
                                                  2.0 * math.pi)
        spin = float(np.abs(k1w[self.in_chain]).max()) if self.in_chain.any() else 0.0
        return StepResult(c_new, a_new, Lagged(u.copy(), w.copy(), torque), st,
                          self.body_omega(x, st), stretch, bend, spin)


class PaperStepper(Stepper):
    """:func:`sd.simulate` with ``rigidity`` = the paper's scheme, in the stepping core
    (:func:`sd.dynamics.stepping.run_steps`: same returns, checkpoints, restart and faults).

    The lagged state is the per-sphere :class:`Lagged` (None before the first step), which
    the checkpoint's :class:`sd.dynamics.trajectory.RunState` carries, so a resumed run is
    bit-identical to an uninterrupted one.  ``meta["rigidity"]`` records the parameters
    and, over this call's steps, the largest stretch and bend of a chain before its
    correction and the largest sphere spin.
    """

    label = "sd.simulate (rigidity='paper')"
    progress_label = "sd.simulate (paper rigidity)"

    def __init__(self, system: System, params: PaperRigidity, lubrication: bool,
                 method: str) -> None:
        self.scheme = PaperScheme(system, params, lubrication)
        self.params = params
        self.method = method
        self.series = tuple(system.boundary.series)
        self.diag = {"max_stretch": 0.0, "max_bend": 0.0, "max_spin": 0.0}

    def _obs(self, st: State, om: np.ndarray) -> dict:
        o = {"omega": om}
        o.update({k: getattr(st, k) for k in self.series})
        return o

    def resume_lag(self, state: RunState, dt: float) -> Lagged | None:
        """The lagged per-sphere state of the checkpoint."""
        if state.sphere_velocity is None:
            return None
        return Lagged(state.sphere_velocity.copy(), state.sphere_spin.copy(),
                      state.sphere_torque.copy())

    def step(self, cur: Cursor, h: float, record: Callable[[dict], None]
             ) -> tuple[np.ndarray, np.ndarray, Lagged]:
        """One step of :class:`PaperScheme` (its diagnostics kept for ``meta``)."""
        res = self.scheme.step(cur.centers, cur.angles, cur.t, h, self.method, cur.lag)
        record(self._obs(res.state, res.body_omega))
        d = self.diag
        d["max_stretch"] = max(d["max_stretch"], res.stretch)
        d["max_bend"] = max(d["max_bend"], res.bend)
        d["max_spin"] = max(d["max_spin"], res.spin)
        return res.centers, res.angles, res.lagged

    def observe(self, centers: np.ndarray, angles: np.ndarray, t: float,
                lag: Lagged | None) -> dict:
        """The free-sphere solve a step from there would start with."""
        return self._obs(*self.scheme.observe(centers, angles, t, lag))

    def state_fields(self, lag: Lagged | None) -> dict:
        """The parameters and the lagged per-sphere state."""
        return {"rigidity": self.params.tag,
                "sphere_velocity": None if lag is None else lag.velocity.copy(),
                "sphere_spin": None if lag is None else lag.spin.copy(),
                "sphere_torque": None if lag is None else lag.torque.copy()}

    def meta(self) -> dict:
        """The parameters and the largest stretch, bend and spin seen."""
        return {"rigidity": dict(asdict(self.params), scheme="paper", **self.diag)}
