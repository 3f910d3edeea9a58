"""FMU shell of the downward perspective camera with virtual-camera image-moment features (fmus.models.camera),
thesis Section 2.1.3."""
import numpy as np

from fmus.models.camera import (
    DESIRED_IMAGE_4_5_2, PIXY_FOCAL, PIXY_HEIGHT, PIXY_WIDTH, POINTS_4_5_2, CameraModel, desired_from_image,
    desired_from_pose, interaction_matrix)
from fmus.shell import FmuShell

MAX_POINTS = 8
_POSE = ["p", "eta"]


class Camera(FmuShell):
    """Camera rigidly attached to the vehicle (default camera frame = body frame, looking down b3), observing a
    planar target of ``n_points`` points (rows 1..n_points of ``points``, in N, NED: ground at z = 0).

    Conventions: fmus/models/camera.py. Wiring: plant p -> p, plant eta -> eta (undelayed; the processing latency
    goes on the connection from this camera's outputs to the controller). Frame rate: the component's step
    (Pixy: 0.02 s); each step takes the image at the end of the step (outputs depend directly on p, eta).

    Desired features: ``desired_mode`` = ``image`` (rows of ``desired_image``: desired normalized virtual-plane
    positions, Section 4.5.2 style; z* unknown, output z_star = 0) or ``pose`` (a level desired pose
    ``desired_p``, ``desired_psi``; z_star = its depth).

    ``features_valid`` is 1 only when all n_points are visible (the desired moments are those of the whole
    target); otherwise q and alpha hold their last valid values (initially q*, alpha*). Points behind the camera
    report u = v = 0 and visible = 0. ``L[1..96]``: the point interaction matrix (2.11), 16 x 6 row-major
    (rows 2k-1, 2k for point k; entry L[6 (r - 1) + c] is row r, column c), in the units of f, with the true
    depth (``interaction_depth`` = 0) or that constant depth estimate; zero rows for unused or invisible points.
    """

    description = "Downward perspective camera, virtual-camera image moments q, alpha (thesis Section 2.1.3)"
    default_step = 0.02

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        points = np.zeros((MAX_POINTS, 3))
        points[:4] = POINTS_4_5_2
        desired = np.zeros((MAX_POINTS, 2))
        desired[:4] = DESIRED_IMAGE_4_5_2
        self.add_parameter("n_points", 4, f"number of target points used (rows of points), 2..{MAX_POINTS}",
                           min=2, max=MAX_POINTS)
        self.add_array_parameter("points", points, "target points in N [m] (NED, one row per point; default "
                                 "Section 4.5.2)", unit="m")
        self.add_parameter("desired_mode", "image", "image: desired_image rows | pose: desired_p, desired_psi",
                           allowed=("image", "pose"))
        self.add_array_parameter("desired_image", desired, "desired normalized virtual-plane positions y^v / f "
                                 "(one row per point; default Section 4.5.2)", unit="1")
        self.add_array_parameter("desired_p", np.array([0.0, 0.0, -1.0]), "desired camera position in N [m] "
                                 "(desired_mode pose; level attitude)", unit="m")
        self.add_parameter("desired_psi", 0.0, "desired yaw [rad] (desired_mode pose)", unit="rad")
        self.add_parameter("focal_length", PIXY_FOCAL, "focal length f [px] (2.10)",
                           unit="px", min=0.0, exclusive_min=True)
        self.add_array_parameter("principal_point", np.array([PIXY_WIDTH / 2, PIXY_HEIGHT / 2]),
                                 "principal point c_u, c_v [px] (2.10)", unit="px")
        self.add_parameter("pixel_ratio", 1.0, "ratio of pixel dimensions alpha: u = c_u + alpha y1 (2.10)",
                           min=0.0, exclusive_min=True)
        self.add_array_parameter("image_size", np.array([PIXY_WIDTH, PIXY_HEIGHT]), "image width (u), height (v) "
                                 "[px]; Pixy 320 x 200", unit="px", min=0.0, exclusive_min=True)
        self.add_array_parameter("camera_offset", np.zeros(3), "p_b^c: camera position in the body frame [m]", unit="m")
        self.add_array_parameter("camera_rotation", np.eye(3), "R_b^c: rotation from body to camera frame")
        self.add_parameter("interaction_depth", 0.0, "depth used in L (2.11) [m]; 0 = true depth p_o3^c",
                           unit="m", min=0.0)
        self.add_parameter("pixel_noise", 0.0, "standard deviation of the pixel noise on u and v [px]",
                           unit="px", min=0.0)
        self.add_parameter("seed", 0, "seed of the pixel noise (numpy default_rng)", min=0)
        self.add_vector_input("p", 3, "vehicle position in N [m] (plant p)", unit="m")
        self.add_vector_input("eta", 3, "vehicle roll, pitch, yaw [rad] (plant eta)", unit="rad")
        self.add_vector_output("q", 3, "image-moment features q (2.17) (held when not valid)", depends_on=_POSE,
                               unit="1")
        self.add_output("alpha", "object orientation alpha [rad] (held when not valid)", depends_on=_POSE, unit="rad")
        self.add_output("features_valid", "1: all points visible, q and alpha valid; 0: held", depends_on=_POSE)
        self.add_output("n_visible", "number of points inside the image", depends_on=_POSE)
        self.add_vector_output("u", MAX_POINTS, "pixel coordinate u of each point [px]", depends_on=_POSE, unit="px")
        self.add_vector_output("v", MAX_POINTS, "pixel coordinate v of each point [px]", depends_on=_POSE, unit="px")
        self.add_vector_output("yv1", MAX_POINTS, "normalized virtual-plane coordinate y1^v / f (2.14)",
                               depends_on=_POSE, unit="1")
        self.add_vector_output("yv2", MAX_POINTS, "normalized virtual-plane coordinate y2^v / f (2.14)",
                               depends_on=_POSE, unit="1")
        self.add_vector_output("visible", MAX_POINTS, "1: point inside the image, 0: outside or unused",
                               depends_on=_POSE)
        self.add_vector_output("q_star", 3, "desired features q*", depends_on=[], unit="1")
        self.add_output("alpha_star", "desired orientation alpha* [rad]", depends_on=[], unit="rad")
        self.add_output("z_star", "desired depth z* [m] (0 when unknown: desired_mode image)", depends_on=[], unit="m")
        self.add_vector_output("L", 2 * MAX_POINTS * 6, "interaction matrix (2.11), 16 x 6 row-major",
                               depends_on=_POSE)
        self.hidden_state = ("model", "rng")
        self.model = None
        self.rng = None

    def initialize(self):
        n = int(self.n_points)
        if not 2 <= n <= MAX_POINTS:
            raise ValueError(f"Camera: n_points must be in 2..{MAX_POINTS}, got {n}")
        if self.desired_mode == "image":
            desired = desired_from_image(self.desired_image[:n])
        elif self.desired_mode == "pose":
            desired = desired_from_pose(self.points[:n], self.desired_p, float(self.desired_psi))
        else:
            raise ValueError(f"Camera: unknown desired_mode {self.desired_mode!r}: allowed values are image, pose")
        self.model = CameraModel(self.points[:n], desired, focal_length=float(self.focal_length),
                                 principal_point=self.principal_point, pixel_ratio=float(self.pixel_ratio),
                                 image_size=self.image_size, offset=self.camera_offset,
                                 r_bc=self.camera_rotation, pixel_noise=float(self.pixel_noise))
        self.rng = np.random.default_rng(int(self.seed))
        self.q_star[:] = desired.q_star
        self.alpha_star = float(desired.alpha_star)
        self.z_star = float(desired.z_star)
        self._measure()

    def step(self, current_time, step_size):
        self._measure()

    def _measure(self):
        m = self.model.measure(self.p, self.eta, self.rng)
        n = len(m.u)
        self.q[:] = m.q
        self.alpha = float(m.alpha)
        self.features_valid = 1.0 if m.valid else 0.0
        self.n_visible = float(m.n_visible)
        for out, values in ((self.u, m.u), (self.v, m.v), (self.yv1, m.yv[:, 0]), (self.yv2, m.yv[:, 1]),
                            (self.visible, m.visible.astype(float))):
            out[:] = 0.0
            out[:n] = values
        depth = m.depth if self.interaction_depth <= 0.0 else np.full(n, float(self.interaction_depth))
        L = np.zeros((2 * MAX_POINTS, 6))
        ok = m.visible & (depth > 0.0)
        if np.any(ok):
            full = interaction_matrix(m.y, np.where(ok, depth, 1.0), self.model.f)
            mask = np.repeat(ok, 2)
            L[:2 * n][mask] = full[mask]
        self.L[:] = L.ravel()

