/* The camera of fmus/models/camera.py (CameraModel.measure, desired_from_image, desired_from_pose,
 * interaction_matrix) with the same checks and messages, and the same operations in the same order as its numpy
 * float64 arithmetic: the 3 x 3 products are portable_linalg.matmul's (sums over the inner index, first to
 * last), the moments' sums are numpy's np.sum over at most 8 terms (sequential from 0 below 8 terms, its
 * pairwise tree of 8 partial sums at 8) and the centroid is np.mean over the rows (sequential, then divided by
 * n). Each double operation is rounded once (no -ffast-math, no FMA contraction) and sin, cos, atan2, sqrt are
 * the libm of Python's math module, so every output is bit-identical. */
#include "camera_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qcs_python_text.h"

const char *const CAMERA_DESIRED_MODE_NAMES[] = {"image", "pose", NULL};

typedef double Mat3[3][3];

/* ------------------------------------------------------------------------- rotations (2.8) */
/* portable_linalg.matmul of 3 x 3 matrices: out = outer(a[:, 0], b[0]), then += outer(a[:, p], b[p]) */
static void mat3_mul(const Mat3 a, const Mat3 b, Mat3 out) {
    Mat3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
    memcpy(out, r, sizeof r);
}

static void rot_x(double phi, Mat3 r) {
    const double c = cos(phi), s = sin(phi);
    const Mat3 m = {{1.0, 0.0, 0.0}, {0.0, c, -s}, {0.0, s, c}};
    memcpy(r, m, sizeof m);
}

static void rot_y(double theta, Mat3 r) {
    const double c = cos(theta), s = sin(theta);
    const Mat3 m = {{c, 0.0, s}, {0.0, 1.0, 0.0}, {-s, 0.0, c}};
    memcpy(r, m, sizeof m);
}

static void rot_z(double psi, Mat3 r) {
    const double c = cos(psi), s = sin(psi);
    const Mat3 m = {{c, -s, 0.0}, {s, c, 0.0}, {0.0, 0.0, 1.0}};
    memcpy(r, m, sizeof m);
}

/* R = Rz(psi) Ry(theta) Rx(phi), body to N (2.8) */
static void rotation_zyx(const double eta[3], Mat3 r) {
    Mat3 z, y, x, zy;
    rot_z(eta[2], z);
    rot_y(eta[1], y);
    rot_x(eta[0], x);
    mat3_mul(z, y, zy);
    mat3_mul(zy, x, r);
}

/* ------------------------------------------------------------------------- moments (2.16) */
/* np.sum of n <= 8 doubles: numpy's pairwise_sum (sequential from 0 below 8 terms, 8 partial sums at 8) */
static double numpy_sum(const double *a, int n) {
    if (n < 8) {
        double total = 0.0;
        for (int i = 0; i < n; i++) total += a[i];
        return total;
    }
    return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
}

/* (y1g^v, y2g^v): yv.mean(axis=0), the rows added first to last */
static void centroid(const double (*yv)[2], int n, double g[2]) {
    for (int j = 0; j < 2; j++) {
        double total = 0.0;
        for (int k = 0; k < n; k++) total += yv[k][j];
        g[j] = total / n;
    }
}

static double power(double x, int i) { return i == 0 ? 1.0 : i == 1 ? x : x * x; } /* numpy's x**0, x**1, x**2 */

/* (2.16): m_ij = sum_k (y1k^v - y1g^v)^i (y2k^v - y2g^v)^j, i + j <= 2 */
static double moment(const double (*yv)[2], int n, int i, int j) {
    double g[2], terms[CAMERA_MAX_POINTS];
    centroid(yv, n, g);
    for (int k = 0; k < n; k++) terms[k] = power(yv[k][0] - g[0], i) * power(yv[k][1] - g[1], j);
    return numpy_sum(terms, n);
}

/* alpha = 1/2 atan2(2 m_11, m_20 - m_02) (Section 2.1.3, end; atan2: the Python module's text) */
static double orientation(const double (*yv)[2], int n) {
    return 0.5 * atan2(2.0 * moment(yv, n, 1, 1), moment(yv, n, 2, 0) - moment(yv, n, 0, 2));
}

/* (2.17) with f = 1: q = [q3 y1g^v, q3 y2g^v, sqrt(m_star / (m_20 + m_02))]; 0 with the message when degenerate */
static int image_features(const double (*yv)[2], int n, double m_star, double q[3], char *error, size_t size) {
    const double m = moment(yv, n, 2, 0) + moment(yv, n, 0, 2);
    if (!(m > 0.0) || !(m_star > 0.0)) {
        char a[40], b[40];
        py_float_repr(m, a, sizeof a);
        py_float_repr(m_star, b, sizeof b);
        snprintf(error, size, "degenerate moments: m_20 + m_02 = %s, m*_20 + m*_02 = %s (need two distinct points)",
                 a, b);
        return 0;
    }
    const double q3 = sqrt(m_star / m); /* (2.17c) */
    double g[2];
    centroid(yv, n, g);
    q[0] = q3 * g[0] / 1.0; /* (2.17a) */
    q[1] = q3 * g[1] / 1.0; /* (2.17b) */
    q[2] = q3;
    return 1;
}

/* desired_from_image: the desired moments, features and orientation of normalized virtual-plane positions */
static int desired_from_image(CameraModel *m, const double (*yv)[2], int n, char *error, size_t size) {
    m->m_star = moment(yv, n, 2, 0) + moment(yv, n, 0, 2);
    if (!image_features(yv, n, m->m_star, m->q_star, error, size)) return 0;
    m->alpha_star = orientation(yv, n);
    m->z_star = 0.0;
    return 1;
}

/* np.isclose(a, b, rtol=0, atol=1e-12) */
static int close_to(double a, double b) {
    if (isfinite(a) && isfinite(b)) return fabs(a - b) <= 1e-12 + 0.0 * fabs(b);
    return a == b;
}

/* desired_from_pose: the camera at p_d, level, yaw psi_d; p_o^v = R_psi^T (p_o^n - p^n) (Section 2.1.3) */
static int desired_from_pose(CameraModel *m, const CameraParameters *c, char *error, size_t size) {
    Mat3 rz;
    rot_z(c->desired_psi, rz);
    double pv[CAMERA_MAX_POINTS][3], yv[CAMERA_MAX_POINTS][2];
    int level = 1;
    for (int k = 0; k < c->n; k++) {
        double d[3];
        for (int j = 0; j < 3; j++) d[j] = c->points[k][j] - c->desired_p[j];
        for (int j = 0; j < 3; j++) pv[k][j] = d[0] * rz[0][j] + d[1] * rz[1][j] + d[2] * rz[2][j];
    }
    for (int k = 0; k < c->n; k++) level = level && pv[k][2] > 0.0;
    for (int k = 0; k < c->n; k++) level = level && close_to(pv[k][2], pv[0][2]);
    if (!level) {
        snprintf(error, size, "the desired pose must be above a horizontal planar target (equal positive depths)");
        return 0;
    }
    for (int k = 0; k < c->n; k++) yv[k][0] = pv[k][0] / pv[k][2], yv[k][1] = pv[k][1] / pv[k][2];
    if (!desired_from_image(m, (const double (*)[2])yv, c->n, error, size)) return 0;
    m->z_star = pv[0][2];
    return 1;
}

/* ------------------------------------------------------------------------- the camera */
int camera_build(CameraModel *m, const CameraParameters *c, char *error, size_t size) {
    memset(m, 0, sizeof *m);
    m->c = *c;
    if (!(2 <= c->n && c->n <= CAMERA_MAX_POINTS)) {
        snprintf(error, size, "n_points must be in 2..%d, got %d", CAMERA_MAX_POINTS, c->n);
        return 0;
    }
    if (c->desired_mode == CAMERA_DESIRED_IMAGE) {
        if (!desired_from_image(m, c->desired_image, c->n, error, size)) return 0;
    } else if (!desired_from_pose(m, c, error, size)) {
        return 0;
    }
    if (!(c->focal_length > 0.0) || !(c->pixel_ratio > 0.0) || !(py_min(c->image_size[0], c->image_size[1]) > 0.0) ||
        c->pixel_noise < 0.0) {
        snprintf(error, size, "focal length, pixel ratio and image size must be positive, pixel noise >= 0");
        return 0;
    }
    if (!(m->m_star > 0.0)) {
        snprintf(error, size, "degenerate desired moments (m*_20 + m*_02 = 0)");
        return 0;
    }
    memcpy(m->q, m->q_star, sizeof m->q);
    m->alpha = m->alpha_star;
    return 1;
}

void camera_measure(CameraModel *m, const double p[3], const double eta[3], const double (*noise)[2],
                    CameraFrame *out) {
    const CameraParameters *c = &m->c;
    const int n = c->n;
    const double f = c->focal_length, cu = c->principal_point[0], cv = c->principal_point[1];
    const double ratio = c->pixel_ratio;
    Mat3 r, rtp, ry, rx;
    rotation_zyx(eta, r);
    int front[CAMERA_MAX_POINTS], ahead[CAMERA_MAX_POINTS];
    for (int k = 0; k < n; k++) {
        /* points_in_camera: p_o^c = R_b^c (R^T (p_o^n - p^n) - p_b^c) (Section 2.1.3) */
        double d[3], body[3], pc[3];
        for (int j = 0; j < 3; j++) d[j] = c->points[k][j] - p[j];
        for (int j = 0; j < 3; j++) body[j] = (d[0] * r[0][j] + d[1] * r[1][j] + d[2] * r[2][j]) - c->offset[j];
        for (int j = 0; j < 3; j++)
            pc[j] = body[0] * c->r_bc[j][0] + body[1] * c->r_bc[j][1] + body[2] * c->r_bc[j][2];
        /* project: y = f [p1/p3, p2/p3] in front of the camera, else 0 (2.10) */
        front[k] = pc[2] > 0.0;
        out->y[k][0] = front[k] ? f * pc[0] / pc[2] : 0.0;
        out->y[k][1] = front[k] ? f * pc[1] / pc[2] : 0.0;
        out->depth[k] = front[k] ? pc[2] : 0.0;
        /* to_pixels: u = c_u + alpha_px y1, v = c_v + y2 (2.10); in_image on the noise-free projection */
        out->u[k] = cu + ratio * out->y[k][0];
        out->v[k] = cv + out->y[k][1];
        out->visible[k] = out->u[k] >= 0.0 && out->u[k] <= c->image_size[0] && out->v[k] >= 0.0 &&
                          out->v[k] <= c->image_size[1] && front[k];
    }
    if (noise)
        for (int k = 0; k < n; k++) {
            out->u[k] = out->u[k] + noise[k][0] * (front[k] ? 1.0 : 0.0);
            out->v[k] = out->v[k] + noise[k][1] * (front[k] ? 1.0 : 0.0);
            out->y[k][0] = (out->u[k] - cu) / ratio; /* from_pixels (2.10) */
            out->y[k][1] = out->v[k] - cv;
        }
    /* virtual_plane (2.14): y^v = beta [I 0] R_theta_phi R_b^c^T [y1, y2, f]^T, R_theta_phi = Ry(theta) Rx(phi) */
    rot_y(eta[1], ry);
    rot_x(eta[0], rx);
    mat3_mul(ry, rx, rtp);
    out->n_visible = 0;
    for (int k = 0; k < n; k++) {
        if (!front[k]) out->u[k] = 0.0, out->v[k] = 0.0;
        const double ray[3] = {out->y[k][0], out->y[k][1], f};
        double rb[3], rv[3];
        for (int j = 0; j < 3; j++) rb[j] = ray[0] * c->r_bc[0][j] + ray[1] * c->r_bc[1][j] + ray[2] * c->r_bc[2][j];
        for (int j = 0; j < 3; j++) rv[j] = rb[0] * rtp[j][0] + rb[1] * rtp[j][1] + rb[2] * rtp[j][2];
        ahead[k] = rv[2] > 0.0;
        out->yv[k][0] = (ahead[k] ? f * rv[0] / rv[2] : 0.0) / f; /* normalized */
        out->yv[k][1] = (ahead[k] ? f * rv[1] / rv[2] : 0.0) / f;
        out->n_visible += out->visible[k];
    }
    int valid = out->n_visible == n;
    for (int k = 0; k < n; k++) valid = valid && ahead[k];
    const double (*yv)[2] = (const double (*)[2])out->yv;
    if (valid) valid = moment(yv, n, 2, 0) + moment(yv, n, 0, 2) > 0.0;
    if (valid) {
        char unused[8];
        image_features(yv, n, m->m_star, m->q, unused, sizeof unused); /* (2.17); m > 0 and m_star > 0 hold */
        m->alpha = orientation(yv, n);
    }
    for (int k = 0; k < n; k++)
        if (!ahead[k]) out->yv[k][0] = 0.0, out->yv[k][1] = 0.0;
    out->valid = valid;
    memcpy(out->q, m->q, sizeof out->q);
    out->alpha = m->alpha;
}

/* (2.11) in the units of f: [-f/z, 0, y1/z, y1 y2/f, -(f + y1^2/f), y2; 0, -f/z, y2/z, f + y2^2/f, -y1 y2/f, -y1] */
void camera_interaction_rows(const double y[2], double z, double f, double *rows) {
    const double y1 = y[0], y2 = y[1];
    const double first[6] = {-f / z, 0.0, y1 / z, y1 * y2 / f, -(f + y1 * y1 / f), y2};
    const double second[6] = {0.0, -f / z, y2 / z, f + y2 * y2 / f, -y1 * y2 / f, -y1};
    memcpy(rows, first, sizeof first);
    memcpy(rows + 6, second, sizeof second);
}
