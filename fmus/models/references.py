"""Reference trajectories for the quadrotor outer loop: p_d, v_d, a_d and psi_d, psi_d_dot, psi_d_ddot.

Conventions (README, Thesis notes): navigation frame N is NED, n3 points down, so heights are
negative (hover at p3 = -1.2 m); the yaw psi is in radians. Everything is analytic, no finite differences.

Trajectories used in the thesis:

* hover set-point: ``Hover([0, 0, -1.2], yaw=radians(17))`` (Section 3.4); ``Hover([0, 0, -1])`` (Sections 4.6
  and 5.4); ``Hover([0, 0, -1.2])`` with psi_d = 0 (Section 3.5.1);
* line: ``PolylinePath([[0.5, 0.5, -1], [-0.5, -0.5, -1]], 0.1, repeat="back_and_forth")`` (Section 5.4);
* triangle: ``PolylinePath([[0.5, 0.5, -1.2], [-0.5, 0.5, -1.2], [-0.5, -0.5, -1.2]], 0.08, repeat="loop")``
  (Section 3.5.2, travelled repeatedly and closing back to the first vertex);
* circle: ``Circle(1.0, 0.2828, center=[0, 0, -1.2], height_amplitude=0.2, height_omega=0.4, yaw=0.2,
  yaw_amplitude=0.2, yaw_omega=0.3)`` (Section 4.5.1: p3_d = -1.2 + 0.2 sin(0.4 t), psi_d = 0.2 + 0.2 sin(0.3 t));
  ``Circle(0.3, 0.04 * pi, center=[0, 0, -1])`` (Section 4.6).

Common to every trajectory (keyword arguments of :class:`Trajectory`):

* ``start_time``: with tau = t - start_time the reference is a function of tau; for t < start_time it holds
  its first point (p = p(tau=0), v = a = 0, psi = psi(tau=0), psi_dot = psi_ddot = 0). The sinusoids also run
  in tau, so the thesis formulas hold literally for start_time = 0.
* height sinusoid ``height_amplitude * sin(height_omega * tau)`` added to p3, with its derivatives; the
  offset of the height is the path's own p3 (hover point, vertices, circle centre).
* yaw ``psi_d = yaw + yaw_amplitude * sin(yaw_omega * tau)``.

Piecewise-linear paths (:class:`PolylinePath`) have constant velocity and zero acceleration on each edge and a
velocity jump at the corners. ``a_d`` is the edge's acceleration, i.e. zero, also at the corners: the jump is
not smoothed and no impulse is modelled. This is exactly what Corollary 3.5 asks for: a reference with zero
horizontal acceleration (p_ddot_d1 = p_ddot_d2 = 0) and |p_ddot_d3| <= epsilon < g (Section 3.3, Corollary 3.5;
Section 3.5.2 says the triangle "satisfies the conditions in Corollary 3.5 on each edge"). At a corner time the
sample is right-continuous: it gives the outgoing edge's velocity. The circle does not satisfy Corollary 3.5
(its horizontal acceleration is v^2/r towards the centre); it is the reference of Chapter 4's predictor-based
controller, which takes a_d as a feedforward.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

REPEAT_MODES = ("hold", "back_and_forth", "loop")
TRAJECTORIES = ("hover", "line", "triangle", "polyline", "circle")

_ZERO3 = np.zeros(3)


@dataclass(frozen=True)
class ReferenceSample:
    """Reference at one time: position p [m], velocity v [m/s], acceleration a [m/s^2] (NED, 3-vectors),
    yaw psi [rad] and its first and second derivatives."""

    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    psi: float
    psi_dot: float
    psi_ddot: float


# ---------------------------------------------------------------------- validation helpers
def _finite(name: str, value) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    return x


def _positive(name: str, value, unit: str) -> float:
    x = _finite(name, value)
    if x <= 0.0:
        raise ValueError(f"{name} must be a positive number [{unit}], got {value!r}")
    return x


def _vector3(name: str, value) -> np.ndarray:
    try:
        v = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be 3 finite numbers [m] (NED), got {value!r}") from None
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be 3 finite numbers [m] (NED), got {value!r}")
    return v


class Sinusoid:
    """f(tau) = offset + amplitude * sin(omega * tau), with its first and second derivatives."""

    def __init__(self, offset: float = 0.0, amplitude: float = 0.0, omega: float = 0.0, name: str = "sinusoid"):
        self.offset = _finite(f"{name} offset", offset)
        self.amplitude = _finite(f"{name} amplitude", amplitude)
        self.omega = _finite(f"{name} omega", omega)
        if self.amplitude != 0.0 and self.omega <= 0.0:
            raise ValueError(f"{name} omega must be a positive angular frequency [rad/s] when its amplitude "
                             f"is not zero, got omega = {omega!r}")

    def evaluate(self, tau: float) -> tuple[float, float, float]:
        if self.amplitude == 0.0:
            return self.offset, 0.0, 0.0
        s, c = math.sin(self.omega * tau), math.cos(self.omega * tau)
        a, w = self.amplitude, self.omega
        return self.offset + a * s, a * w * c, -a * w * w * s


# ---------------------------------------------------------------------- trajectories
class Trajectory:
    """Base class: a path p(tau) with derivatives, a height sinusoid on p3, a yaw profile and a start time."""

    def __init__(self, *, start_time: float = 0.0, yaw: float = 0.0, yaw_amplitude: float = 0.0,
                 yaw_omega: float = 0.0, height_amplitude: float = 0.0, height_omega: float = 0.0):
        self.start_time = _finite("start_time", start_time)
        self.yaw = Sinusoid(yaw, yaw_amplitude, yaw_omega, name="yaw")
        self.height = Sinusoid(0.0, height_amplitude, height_omega, name="height")

    def path(self, tau: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity, acceleration of the path alone at tau = t - start_time >= 0."""
        raise NotImplementedError

    @property
    def constant(self) -> bool:
        """True when every sample is the same (a hover point without sinusoids, before and after start_time)."""
        return False

    def path_floats(self, tau: float) -> tuple[list, list, list]:
        """:meth:`path` as lists of floats (subclasses with a float formula override it)."""
        p, v, a = self.path(tau)
        return p.tolist(), v.tolist(), a.tolist()

    def sample(self, t: float) -> ReferenceSample:
        p, v, a, psi, psi_dot, psi_ddot = self.sample_floats(t)
        return ReferenceSample(np.array(p), np.array(v), np.array(a), psi, psi_dot, psi_ddot)

    def sample_floats(self, t: float) -> tuple[list, list, list, float, float, float]:
        """(p, v, a, psi, psi_dot, psi_ddot) at t as floats: :meth:`sample` without the arrays (the FMU's path)."""
        tau = float(t) - self.start_time
        # A tiny tolerance keeps a start placed on a grid point from flipping with the rounding of k*h.
        holding = tau < -1e-12 * max(1.0, abs(float(t)))
        tau = max(tau, 0.0)
        p, v, a = self.path_floats(0.0 if holding else tau)
        h, h_dot, h_ddot = self.height.evaluate(0.0 if holding else tau)
        p = [p[0], p[1], p[2] + h]
        psi, psi_dot, psi_ddot = self.yaw.evaluate(0.0 if holding else tau)
        if holding:
            v, a = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
            psi_dot = psi_ddot = 0.0
        else:
            v = [v[0], v[1], v[2] + h_dot]
            a = [a[0], a[1], a[2] + h_ddot]
        return p, v, a, psi, psi_dot, psi_ddot


class Hover(Trajectory):
    """Constant set-point p_d = point (Sections 3.4, 3.5.1, 4.6, 5.4)."""

    def __init__(self, point, **common):
        super().__init__(**common)
        self.point = _vector3("hover point", point)

    def path(self, tau):
        return self.point, _ZERO3, _ZERO3

    @property
    def constant(self) -> bool:
        return self.height.amplitude == 0.0 and self.yaw.amplitude == 0.0

    def path_floats(self, tau):
        return self.point.tolist(), [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]


class PolylinePath(Trajectory):
    """Vertices joined by straight edges travelled at constant ``speed`` [m/s].

    ``repeat``: ``"hold"`` travels v_1 .. v_n once and holds v_n; ``"loop"`` closes the polygon back to v_1 and
    repeats (the triangle of Section 3.5.2); ``"back_and_forth"`` goes v_1 .. v_n .. v_1 and repeats (the line of
    Section 5.4). For two vertices ``loop`` and ``back_and_forth`` are the same motion.
    Velocity is constant on each edge and jumps at corners; acceleration is zero (see the module docstring).
    """

    def __init__(self, vertices, speed: float, repeat: str = "hold", **common):
        super().__init__(**common)
        try:
            pts = np.array(vertices, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"vertices must be an (n, 3) array of numbers with n >= 2, got {vertices!r}") from None
        if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] < 2:
            raise ValueError(f"vertices must be an (n, 3) array with n >= 2 vertices, got shape {pts.shape}")
        if not np.all(np.isfinite(pts)):
            raise ValueError("vertices must be finite numbers [m]")
        if repeat not in REPEAT_MODES:
            raise ValueError(f"repeat must be one of {', '.join(REPEAT_MODES)}; got {repeat!r}")
        self.speed = _positive("speed", speed, "m/s")
        self.vertices, self.repeat = pts, repeat
        if repeat == "loop":
            route = np.vstack([pts, pts[:1]])
        elif repeat == "back_and_forth":
            route = np.vstack([pts, pts[-2::-1]])
        else:
            route = pts
        edges = np.diff(route, axis=0)
        lengths = np.linalg.norm(edges, axis=1)
        if np.any(lengths == 0.0):
            k = int(np.flatnonzero(lengths == 0.0)[0])
            n = len(pts)
            raise ValueError(f"vertices {k % n + 1} and {(k + 1) % n + 1} coincide: every edge must have positive "
                             "length" + (" (with repeat='loop' the path closes by itself: leave out a closing "
                                         "vertex equal to the first)" if repeat == "loop" else ""))
        self._route = route
        self._unit = edges / lengths[:, None]
        self._cum = np.concatenate([[0.0], np.cumsum(lengths)])
        self.length = float(self._cum[-1])  # of one cycle (route), or of the whole path for "hold"

    @property
    def period(self) -> float:
        """Time of one cycle [s] (of the whole path for ``hold``)."""
        return self.length / self.speed

    def route_times(self) -> np.ndarray:
        """Times at which the route's points are reached in the first cycle (absolute, including start_time)."""
        return self.start_time + self._cum / self.speed

    def path(self, tau):
        s_raw = self.speed * tau
        tol = 1e-12 * max(1.0, s_raw)
        if self.repeat == "hold":
            if s_raw >= self.length - tol:
                return self._route[-1], _ZERO3, _ZERO3
            s = s_raw
        else:
            s = s_raw % self.length
            if self.length - s <= tol:
                s = 0.0
        k = min(int(np.searchsorted(self._cum, s + tol, side="right")) - 1, len(self._unit) - 1)
        p = self._route[k] + (s - self._cum[k]) * self._unit[k]
        return p, self.speed * self._unit[k], _ZERO3


class Circle(Trajectory):
    """Horizontal circle p = center + radius [cos th, sin th, 0], th = phase0 + direction * (speed/radius) tau.

    ``direction`` +1 turns from n1 towards n2 (clockwise seen from above in NED), -1 the other way. The height is
    center[2] (plus the height sinusoid). Sections 4.5.1 (unit circle, 0.2828 m/s) and 4.6 (0.3 m, 0.04 pi m/s).
    """

    def __init__(self, radius: float, speed: float, center=(0.0, 0.0, 0.0), phase0: float = 0.0,
                 direction: int = 1, **common):
        super().__init__(**common)
        self.radius = _positive("radius", radius, "m")
        self.speed = _positive("speed", speed, "m/s")
        self.center = _vector3("circle center", center)
        self.phase0 = _finite("phase0", phase0)
        if direction not in (1, -1):
            raise ValueError(f"direction must be +1 or -1, got {direction!r}")
        self.direction = int(direction)
        self.omega = self.direction * self.speed / self.radius  # signed angular rate [rad/s]

    def path(self, tau):
        th = self.phase0 + self.omega * tau
        c, s = math.cos(th), math.sin(th)
        r, w = self.radius, self.omega
        p = self.center + np.array([r * c, r * s, 0.0])
        v = np.array([-r * w * s, r * w * c, 0.0])
        a = np.array([-r * w * w * c, -r * w * w * s, 0.0])  # |a| = v^2 / r, towards the centre
        return p, v, a

    def path_floats(self, tau):
        th = self.phase0 + self.omega * tau
        c, s = math.cos(th), math.sin(th)
        r, w = self.radius, self.omega
        x, y, z = self.center.tolist()
        return ([x + r * c, y + r * s, z + 0.0], [-r * w * s, r * w * c, 0.0],
                [-r * w * w * c, -r * w * w * s, 0.0])  # |a| = v^2 / r, towards the centre


# ---------------------------------------------------------------------- from flat parameters (the FMU's)
def build_reference(trajectory: str, *, point=(0.0, 0.0, -1.2), end_point=(0.0, 0.0, -1.2),
                    vertices=None, n_vertices: int | None = None, speed: float = 0.1, repeat: str = "loop",
                    radius: float = 1.0, center=(0.0, 0.0, -1.2), phase0: float = 0.0, direction: int = 1,
                    **common) -> Trajectory:
    """The trajectory named ``trajectory`` from flat parameters, as the Reference FMU has them.

    hover: ``point``; line: ``point`` -> ``end_point``; triangle: the first 3 rows of ``vertices``
    (``n_vertices`` must be 3); polyline: the first ``n_vertices`` rows; line/triangle/polyline use ``speed`` and
    ``repeat``; circle: ``radius``, ``speed``, ``center``, ``phase0``, ``direction``. ``common`` are
    :class:`Trajectory`'s keyword arguments (start_time, yaw, yaw_amplitude, yaw_omega, height_amplitude,
    height_omega).
    """
    if trajectory not in TRAJECTORIES:
        raise ValueError(f"trajectory must be one of {', '.join(TRAJECTORIES)}; got {trajectory!r}")
    if repeat not in REPEAT_MODES:
        raise ValueError(f"repeat must be one of {', '.join(REPEAT_MODES)}; got {repeat!r}")
    if trajectory == "hover":
        return Hover(point, **common)
    if trajectory == "circle":
        return Circle(radius, speed, center, phase0, direction, **common)
    if trajectory == "line":
        start, end = _vector3("line start point", point), _vector3("line end_point", end_point)
        if np.array_equal(start, end):
            raise ValueError(f"line needs end_point different from point, both are {start.tolist()}")
        return PolylinePath([start, end], speed, repeat, **common)
    pts = np.array(vertices if vertices is not None else np.zeros((0, 3)), dtype=float)
    n = len(pts) if n_vertices is None else int(n_vertices)
    if not 2 <= n <= len(pts):
        raise ValueError(f"n_vertices must be between 2 and {len(pts)} (the vertices given), got {n}")
    if trajectory == "triangle" and n != 3:
        raise ValueError(f"triangle needs n_vertices = 3, got {n} (use trajectory 'polyline' for other counts)")
    return PolylinePath(pts[:n], speed, repeat, **common)
