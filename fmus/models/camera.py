"""Perspective camera and image-moment features of the virtual camera (thesis Section 2.1.3), numpy only.

Conventions (all documented here, used everywhere in this module):

* Navigation frame N is NED: n3 points down, heights are negative (a vehicle 1 m above the ground is at
  p3 = -1), the planar target lies on the ground z = 0 (any constant z works: the target only has to be planar
  and horizontal for (2.16)-(2.19)). Euler angles eta = [phi, theta, psi], ZYX: R = Rz(psi) Ry(theta) Rx(phi),
  body to N (the plant's convention, fmus/models/outer_loop.rotation_zyx).
* Camera frame C: p_o^c = R_b^c (p_o^b - p_b^c), p_o^b = R^T (p_o^n - p^n) (Section 2.1.3). Default p_b^c = 0,
  R_b^c = I: camera frame = body frame, c1 forward, c2 right, c3 down. A downward camera then sees the ground
  target at positive depth p_o3^c > 0 whenever the vehicle is above it. Points with p_o3^c <= 0 are behind the
  camera: never visible, their image coordinates are reported as 0.
* Image coordinates (2.10): y1 = f p_o1^c / p_o3^c = (u - c_u) / alpha_px, y2 = f p_o2^c / p_o3^c = v - c_v,
  with f the focal length in pixels, (c_u, c_v) the principal point in pixels and alpha_px the pixel ratio, i.e.
  u = c_u + alpha_px y1 and v = c_v + y2 exactly as printed (u runs along c1, v along c2). "Normalized"
  coordinates are y / f (f = 1); Section 4.5.2 gives its desired image positions in normalized coordinates.
* Field of view: a point is visible when it is in front of the camera and 0 <= u <= width, 0 <= v <= height.
* Virtual camera C^v (2.12)-(2.14): origin at the camera, c3^v = n3, yawed by psi: p_o^v = R_psi^T (p_o^n - p_c^n).
  The reprojection (2.14) is y^v = beta [I 0] R_theta_phi R_b^c^T [y1, y2, f]^T with
  beta = f / (n3^T R_theta_phi R_b^c^T [y1, y2, f]^T) and R_theta_phi = Ry(theta) Rx(phi) = R_psi^T R. The thesis
  prints "R_phi R_theta"; for the ZYX angles of (2.8) the product that removes roll and pitch is Ry(theta) Rx(phi)
  (tested: the virtual-plane coordinates do not change under pure roll/pitch, to 1e-9). With a camera offset
  p_b^c != 0 the camera centre p_c = p + R p_b^c moves when the vehicle rolls, so that invariance then holds for
  the directions but not for the points' virtual coordinates (the thesis assumes p_b^c = 0).
* Moments (2.16) are centred moments of the N_p visible points in the virtual plane; this module computes them in
  normalized virtual coordinates (y^v / f). The features (2.17) do not depend on f, as long as the desired
  moments m*_ij are in the same units: q1 = q3 y1g^v / f, q2 = q3 y2g^v / f, q3 = sqrt((m*_20 + m*_02)/(m_20 + m_02)).
  For a planar horizontal target q = p_g^v / z*, with p_g^v the target centroid in C^v and z* the desired depth,
  which is why (2.19) q' = -sk(psi_dot b3) q - v^v / z* holds exactly (v^v = R_psi^T v, the velocity in C^v).
* Object orientation: alpha = 1/2 atan2(2 m_11, m_20 - m_02). The thesis prints 1/2 arctan(2 m_11 / (m_20 - m_02)),
  which jumps by pi/2 whenever m_20 - m_02 changes sign (it does for the Section 4.5.2 target, where
  m_20 - m_02 = -0.04 at the desired pose); atan2 equals it modulo pi/2 and is continuous except at
  alpha = +-pi/2. alpha' = -psi_dot; alpha is defined modulo pi (:func:`wrap_half_pi`).
* Features need the full target: the desired moments are those of all n points, so moments of a subset are
  wrong (the centroid moves). :class:`CameraModel` flags features invalid unless all points are visible, and
  then holds the last valid q and alpha (outputs stay finite; the flag says they are stale).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .portable_linalg import matmul

#: Pixy (CMUcam5)-like defaults: 320 x 200 pixels, about 75 deg horizontal field of view, 50 Hz.
PIXY_WIDTH, PIXY_HEIGHT, PIXY_FOCAL, PIXY_RATE = 320.0, 200.0, 208.0, 50.0
#: Section 4.5.2: object points in N [m] and their desired normalized image positions.
POINTS_4_5_2 = np.array([[0.1, -0.1, 0.0], [0.2, 0.2, 0.0], [-0.3, 0.3, 0.0], [-0.4, -0.4, 0.0]])
DESIRED_IMAGE_4_5_2 = POINTS_4_5_2[:, :2].copy()
MIN_POINTS = 2  # m_20 + m_02 > 0 needs two distinct points; alpha needs a non-degenerate (non-circular) set


# ---------------------------------------------------------------------------------------------- rotations
def rot_x(phi: float) -> np.ndarray:
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(psi: float) -> np.ndarray:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_zyx(eta) -> np.ndarray:
    """R = Rz(psi) Ry(theta) Rx(phi), body to N (2.8)."""
    phi, theta, psi = (float(a) for a in eta)
    return matmul(matmul(rot_z(psi), rot_y(theta)), rot_x(phi))


def skew(w) -> np.ndarray:
    w1, w2, w3 = (float(a) for a in w)
    return np.array([[0.0, -w3, w2], [w3, 0.0, -w1], [-w2, w1, 0.0]])


def wrap_half_pi(a: float) -> float:
    """a modulo pi into [-pi/2, pi/2): the object orientation alpha is defined modulo pi."""
    return (float(a) + 0.5 * math.pi) % math.pi - 0.5 * math.pi


# ---------------------------------------------------------------------------------------------- projection
def points_in_camera(points_n, p, eta, offset=None, r_bc=None) -> np.ndarray:
    """p_o^c = R_b^c (R^T (p_o^n - p^n) - p_b^c) for each row of ``points_n`` (Section 2.1.3)."""
    pts = np.atleast_2d(np.asarray(points_n, dtype=float))
    body = matmul(pts - np.asarray(p, dtype=float), rotation_zyx(eta))  # rows R^T (p_o - p)
    if offset is not None:
        body = body - np.asarray(offset, dtype=float)
    return body if r_bc is None else matmul(body, np.asarray(r_bc, dtype=float).T)


def project(points_c, f: float) -> tuple[np.ndarray, np.ndarray]:
    """(2.10): y = f [p1/p3, p2/p3] per row, and the mask of points in front of the camera (p3 > 0).
    Rows behind the camera get y = 0."""
    pc = np.atleast_2d(np.asarray(points_c, dtype=float))
    front = pc[:, 2] > 0.0
    y = np.zeros((len(pc), 2))
    y[front] = f * pc[front, :2] / pc[front, 2:3]
    return y, front


def to_pixels(y, cu: float, cv: float, pixel_ratio: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(2.10) inverted: u = c_u + alpha_px y1, v = c_v + y2."""
    y = np.atleast_2d(np.asarray(y, dtype=float))
    return cu + pixel_ratio * y[:, 0], cv + y[:, 1]


def from_pixels(u, v, cu: float, cv: float, pixel_ratio: float = 1.0) -> np.ndarray:
    """(2.10): y1 = (u - c_u) / alpha_px, y2 = v - c_v."""
    return np.column_stack([(np.asarray(u, dtype=float) - cu) / pixel_ratio, np.asarray(v, dtype=float) - cv])


def in_image(u, v, width: float, height: float, front=None) -> np.ndarray:
    """Field-of-view check: 0 <= u <= width and 0 <= v <= height (and in front of the camera)."""
    u, v = np.asarray(u, dtype=float), np.asarray(v, dtype=float)
    inside = (u >= 0.0) & (u <= width) & (v >= 0.0) & (v <= height)
    return inside if front is None else inside & np.asarray(front, dtype=bool)


def interaction_matrix(y, depth, f: float = 1.0) -> np.ndarray:
    """(2.11) stacked for all points: [y1'; y2'] = L [v^b; omega^b] (2N x 6), y in the units of f.

    For f = 1 this is the printed L; for f != 1 the rotational entries carry f: y1 y2 / f, -(f + y1^2 / f),
    y2 and f + y2^2 / f, -y1 y2 / f, -y1 (from (2.9) and (2.10)). ``depth`` is p_o3^c per point (true or an
    estimate)."""
    y = np.atleast_2d(np.asarray(y, dtype=float))
    z = np.broadcast_to(np.asarray(depth, dtype=float), (len(y),))
    out = np.zeros((2 * len(y), 6))
    for k, ((y1, y2), zk) in enumerate(zip(y, z)):
        out[2 * k] = [-f / zk, 0.0, y1 / zk, y1 * y2 / f, -(f + y1 * y1 / f), y2]
        out[2 * k + 1] = [0.0, -f / zk, y2 / zk, f + y2 * y2 / f, -y1 * y2 / f, -y1]
    return out


def virtual_plane(y, phi: float, theta: float, f: float = 1.0, r_bc=None) -> tuple[np.ndarray, np.ndarray]:
    """(2.14): reprojection of image points y (units of f) onto the virtual image plane, from roll and pitch.

    y^v = beta [I 0] Ry(theta) Rx(phi) R_b^c^T [y1, y2, f]^T, beta = f / (third row of the same); returns y^v and
    the mask of rays that hit the virtual plane in front (beta > 0)."""
    y = np.atleast_2d(np.asarray(y, dtype=float))
    rays = np.column_stack([y, np.full(len(y), float(f))])
    if r_bc is not None:
        rays = matmul(rays, np.asarray(r_bc, dtype=float))  # rows R_b^c^T d^c
    rays = matmul(rays, matmul(rot_y(theta), rot_x(phi)).T)
    ok = rays[:, 2] > 0.0
    yv = np.zeros((len(y), 2))
    yv[ok] = f * rays[ok, :2] / rays[ok, 2:3]
    return yv, ok


def virtual_coordinates(points_n, p, psi: float) -> np.ndarray:
    """p_o^v = R_psi^T (p_o^n - p^n) (Section 2.1.3, camera at p)."""
    return matmul(np.atleast_2d(np.asarray(points_n, dtype=float)) - np.asarray(p, dtype=float), rot_z(psi))


# ---------------------------------------------------------------------------------------------- moments
def centroid(yv) -> np.ndarray:
    """(y1g^v, y2g^v): the mean of the points (Section 2.1.3)."""
    return np.atleast_2d(np.asarray(yv, dtype=float)).mean(axis=0)


def moment(yv, i: int, j: int) -> float:
    """(2.16): m_ij = sum_k (y1k^v - y1g^v)^i (y2k^v - y2g^v)^j."""
    d = np.atleast_2d(np.asarray(yv, dtype=float)) - centroid(yv)
    return float(np.sum(d[:, 0] ** i * d[:, 1] ** j))


def moment_rate(yv, i: int, j: int, v_v, psi_dot: float, depth: float) -> float:
    """(2.16): m_ij' = (i + j) m_ij v3^v / z + (i m_{i-1,j+1} - j m_{i+1,j-1}) psi_dot (planar target at depth z)."""
    rot = (i * moment(yv, i - 1, j + 1) if i > 0 else 0.0) - (j * moment(yv, i + 1, j - 1) if j > 0 else 0.0)
    return (i + j) * moment(yv, i, j) * float(v_v[2]) / depth + rot * psi_dot


def orientation(yv) -> float:
    """Object orientation alpha = 1/2 atan2(2 m_11, m_20 - m_02) (Section 2.1.3, end; atan2: module text)."""
    return 0.5 * math.atan2(2.0 * moment(yv, 1, 1), moment(yv, 2, 0) - moment(yv, 0, 2))


def image_features(yv, m_star: float, f: float = 1.0) -> np.ndarray:
    """(2.17): q = [q3 y1g^v / f, q3 y2g^v / f, sqrt(m_star / (m_20 + m_02))], m_star = m*_20 + m*_02 (units of f)."""
    m = moment(yv, 2, 0) + moment(yv, 0, 2)
    if not m > 0.0 or not m_star > 0.0:
        raise ValueError(f"degenerate moments: m_20 + m_02 = {m}, m*_20 + m*_02 = {m_star} (need two distinct "
                         "points)")
    q3 = math.sqrt(m_star / m)  # (2.17c)
    g = centroid(yv)
    return np.array([q3 * g[0] / f, q3 * g[1] / f, q3])  # (2.17a), (2.17b)


def feature_rate(q, v_v, psi_dot: float, z_star: float) -> np.ndarray:
    """(2.19): q' = -sk(psi_dot b3) q - v^v / z* (= (4.46): -psi_dot A0bar q - lambda v^v, lambda = 1/z*)."""
    return matmul(-skew([0.0, 0.0, psi_dot]), np.asarray(q, dtype=float)) - np.asarray(v_v, dtype=float) / z_star


@dataclass
class DesiredFeatures:
    """Desired moments and features: m_star = m*_20 + m*_02 (normalized), q*, alpha*, z* (0 when unknown)."""

    m_star: float
    q_star: np.ndarray
    alpha_star: float
    z_star: float
    image: np.ndarray  # desired normalized virtual-plane coordinates, one row per point


def desired_from_image(yv_star) -> DesiredFeatures:
    """Desired features from desired normalized virtual-plane positions (Section 4.5.2 style); z* unknown."""
    yv_star = np.atleast_2d(np.asarray(yv_star, dtype=float))
    m_star = moment(yv_star, 2, 0) + moment(yv_star, 0, 2)
    return DesiredFeatures(m_star, image_features(yv_star, m_star), orientation(yv_star), 0.0, yv_star.copy())


def desired_from_pose(points_n, p_d, psi_d: float = 0.0) -> DesiredFeatures:
    """Desired features of a level desired pose (camera at p_d, yaw psi_d): z* = p_o3^v, q* = p_g^v / z*."""
    pv = virtual_coordinates(points_n, p_d, psi_d)
    if not np.all(pv[:, 2] > 0.0) or not np.allclose(pv[:, 2], pv[0, 2], rtol=0.0, atol=1e-12):
        raise ValueError("the desired pose must be above a horizontal planar target (equal positive depths)")
    out = desired_from_image(pv[:, :2] / pv[:, 2:3])
    out.z_star = float(pv[0, 2])
    return out


# ---------------------------------------------------------------------------------------------- camera
@dataclass
class CameraMeasurement:
    """One frame: pixels u, v, image coordinates y (units of f), normalized virtual-plane coordinates yv,
    visibility, depth p_o3^c, and the features (held from the last valid frame when ``valid`` is False)."""

    u: np.ndarray
    v: np.ndarray
    y: np.ndarray
    yv: np.ndarray
    visible: np.ndarray
    depth: np.ndarray
    n_visible: int
    valid: bool
    q: np.ndarray
    alpha: float


class CameraModel:
    """Camera of Section 2.1.3 observing ``points`` (n x 3 in N); features against ``desired``.

    :meth:`measure` takes the vehicle position and attitude and a numpy Generator (or None: no noise) and
    returns a :class:`CameraMeasurement`. Pixel noise (standard deviation ``pixel_noise`` px, independent on u
    and v) is drawn for every point every frame (so the random stream does not depend on visibility) and
    enters the image and virtual coordinates through (2.10) and (2.14); visibility is judged on the noise-free
    projection. Features are valid only when all points are visible (module text); otherwise q and alpha
    keep their last valid values (initially q* and alpha* of ``desired``).
    """

    def __init__(self, points, desired: DesiredFeatures, *, focal_length: float = PIXY_FOCAL,
                 principal_point=(PIXY_WIDTH / 2, PIXY_HEIGHT / 2), pixel_ratio: float = 1.0,
                 image_size=(PIXY_WIDTH, PIXY_HEIGHT), offset=None, r_bc=None, pixel_noise: float = 0.0):
        self.points = np.atleast_2d(np.asarray(points, dtype=float)).copy()
        n = len(self.points)
        if n < MIN_POINTS or self.points.shape[1] != 3:
            raise ValueError(f"need at least {MIN_POINTS} points as rows [x, y, z], got shape {self.points.shape}")
        if not focal_length > 0.0 or not pixel_ratio > 0.0 or not min(image_size) > 0.0 or pixel_noise < 0.0:
            raise ValueError("focal length, pixel ratio and image size must be positive, pixel noise >= 0")
        if not desired.m_star > 0.0:
            raise ValueError("degenerate desired moments (m*_20 + m*_02 = 0)")
        self.desired = desired
        self.f, self.ratio, self.noise = float(focal_length), float(pixel_ratio), float(pixel_noise)
        self.cu, self.cv = (float(a) for a in principal_point)
        self.width, self.height = (float(a) for a in image_size)
        self.offset = None if offset is None else np.asarray(offset, dtype=float).copy()
        self.r_bc = None if r_bc is None else np.asarray(r_bc, dtype=float).copy()
        self.q = desired.q_star.copy()
        self.alpha = float(desired.alpha_star)

    def measure(self, p, eta, rng=None) -> CameraMeasurement:
        n = len(self.points)
        pc = points_in_camera(self.points, p, eta, self.offset, self.r_bc)
        y, front = project(pc, self.f)  # (2.10)
        u, v = to_pixels(y, self.cu, self.cv, self.ratio)
        visible = in_image(u, v, self.width, self.height, front)
        if rng is not None and self.noise > 0.0:
            noise = rng.normal(0.0, self.noise, size=(n, 2))
            u, v = u + noise[:, 0] * front, v + noise[:, 1] * front
            y = from_pixels(u, v, self.cu, self.cv, self.ratio)
        u, v = np.where(front, u, 0.0), np.where(front, v, 0.0)
        yv, ahead = virtual_plane(y, float(eta[0]), float(eta[1]), self.f, self.r_bc)  # (2.14)
        yv = yv / self.f  # normalized
        n_visible = int(np.count_nonzero(visible))
        valid = n_visible == n and bool(np.all(ahead))
        if valid:
            m = moment(yv, 2, 0) + moment(yv, 0, 2)
            valid = m > 0.0
        if valid:
            self.q = image_features(yv, self.desired.m_star)  # (2.17)
            self.alpha = orientation(yv)
        return CameraMeasurement(u, v, y, np.where(ahead[:, None], yv, 0.0), visible, np.where(front, pc[:, 2], 0.0),
                                 n_visible, valid, self.q.copy(), self.alpha)
