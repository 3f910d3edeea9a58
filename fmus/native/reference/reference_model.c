/* The reference trajectories of fmus/models/references.py: the same checks with the same messages, and the
 * same operations in the same order as its float path (Trajectory.sample_floats, and PolylinePath.path on
 * numpy's elementwise float64 arithmetic), so every sample is bit-identical: each double operation is rounded
 * once (no -ffast-math, no FMA contraction) and sin, cos come from the same libm as Python's math module. */
#include "reference_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qcs_python_text.h"

const char *const REFERENCE_TRAJECTORY_NAMES[] = {"hover", "line", "triangle", "polyline", "circle", NULL};
const char *const REFERENCE_REPEAT_NAMES[] = {"hold", "back_and_forth", "loop", NULL};

/* ------------------------------------------------------------------------- checks (references._finite, ...) */
static int finite_or_error(const char *name, double x, char *error, size_t size) {
    if (isfinite(x)) return 1;
    char text[64];
    py_float_repr(x, text, sizeof text);
    snprintf(error, size, "%s must be a finite number, got %s", name, text);
    return 0;
}

static int positive_or_error(const char *name, double x, const char *unit, char *error, size_t size) {
    if (!finite_or_error(name, x, error, size)) return 0;
    if (x > 0.0) return 1;
    char text[64];
    py_float_repr(x, text, sizeof text);
    snprintf(error, size, "%s must be a positive number [%s], got %s", name, unit, text);
    return 0;
}

/* [a, b, c] with each float as repr */
static void list_text(const double x[3], char *out, size_t size) {
    char a[40], b[40], c[40];
    py_float_repr(x[0], a, sizeof a);
    py_float_repr(x[1], b, sizeof b);
    py_float_repr(x[2], c, sizeof c);
    snprintf(out, size, "[%s, %s, %s]", a, b, c);
}

static int vector3_or_error(const char *name, const double x[3], char *error, size_t size) {
    if (isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2])) return 1;
    char text[160];
    py_numpy_repr(x, 3, text, sizeof text);
    snprintf(error, size, "%s must be 3 finite numbers [m] (NED), got %s", name, text);
    return 0;
}

/* Sinusoid.__init__ */
static int sinusoid(ReferenceSinusoid *s, double offset, double amplitude, double omega, const char *name,
                    char *error, size_t size) {
    char label[64];
    snprintf(label, sizeof label, "%s offset", name);
    if (!finite_or_error(label, offset, error, size)) return 0;
    snprintf(label, sizeof label, "%s amplitude", name);
    if (!finite_or_error(label, amplitude, error, size)) return 0;
    snprintf(label, sizeof label, "%s omega", name);
    if (!finite_or_error(label, omega, error, size)) return 0;
    if (amplitude != 0.0 && omega <= 0.0) {
        char text[64];
        py_float_repr(omega, text, sizeof text);
        snprintf(error, size, "%s omega must be a positive angular frequency [rad/s] when its amplitude is not "
                 "zero, got omega = %s", name, text);
        return 0;
    }
    s->offset = offset, s->amplitude = amplitude, s->omega = omega;
    return 1;
}

/* Sinusoid.evaluate: offset + a sin(w tau), a w cos(w tau), -a w^2 sin(w tau) */
static void sinusoid_evaluate(const ReferenceSinusoid *s, double tau, double out[3]) {
    if (s->amplitude == 0.0) {
        out[0] = s->offset, out[1] = 0.0, out[2] = 0.0;
        return;
    }
    const double sn = sin(s->omega * tau), cs = cos(s->omega * tau);
    const double a = s->amplitude, w = s->omega;
    out[0] = s->offset + a * sn;
    out[1] = a * w * cs;
    out[2] = -a * w * w * sn;
}

/* Trajectory.__init__ */
static int trajectory_common(ReferenceModel *m, const ReferenceParameters *q, double origin, char *error,
                             size_t size) {
    if (!finite_or_error("start_time", origin, error, size)) return 0;
    m->start_time = origin;
    if (!sinusoid(&m->yaw, q->yaw, q->yaw_amplitude, q->yaw_omega, "yaw", error, size)) return 0;
    return sinusoid(&m->height, 0.0, q->height_amplitude, q->height_omega, "height", error, size);
}

/* PolylinePath.__init__ on the n points pts */
static int polyline(ReferenceModel *m, const ReferenceParameters *q, double origin, const double (*pts)[3], int n,
                    char *error, size_t size) {
    if (!trajectory_common(m, q, origin, error, size)) return 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < 3; j++)
            if (!isfinite(pts[i][j])) {
                snprintf(error, size, "vertices must be finite numbers [m]");
                return 0;
            }
    if (!positive_or_error("speed", q->speed, "m/s", error, size)) return 0;
    m->speed = q->speed;
    m->repeat = q->repeat;
    int r = 0;
    for (int i = 0; i < n; i++) memcpy(m->route[r++], pts[i], sizeof pts[i]);
    if (q->repeat == REFERENCE_LOOP) memcpy(m->route[r++], pts[0], sizeof pts[0]);
    else if (q->repeat == REFERENCE_BACK_AND_FORTH)
        for (int i = n - 2; i >= 0; i--) memcpy(m->route[r++], pts[i], sizeof pts[i]);
    m->n_route = r;
    double lengths[REFERENCE_MAX_ROUTE - 1];
    for (int k = 0; k + 1 < r; k++) {
        double e[3];
        for (int j = 0; j < 3; j++) e[j] = m->route[k + 1][j] - m->route[k][j]; /* np.diff */
        lengths[k] = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);             /* np.linalg.norm, axis 1 */
        if (lengths[k] == 0.0) {
            snprintf(error, size, "vertices %d and %d coincide: every edge must have positive length%s", k % n + 1,
                     (k + 1) % n + 1, q->repeat == REFERENCE_LOOP ? " (with repeat='loop' the path closes by itself: "
                     "leave out a closing vertex equal to the first)" : "");
            return 0;
        }
        for (int j = 0; j < 3; j++) m->unit[k][j] = e[j] / lengths[k];
    }
    m->cum[0] = 0.0;
    for (int k = 0; k + 1 < r; k++) m->cum[k + 1] = m->cum[k] + lengths[k]; /* np.cumsum */
    m->length = m->cum[r - 1];
    return 1;
}

int reference_build(ReferenceModel *m, const ReferenceParameters *q, double origin, char *error, size_t size) {
    memset(m, 0, sizeof *m);
    m->kind = q->trajectory;
    switch (q->trajectory) {
    case REFERENCE_HOVER:
        if (!trajectory_common(m, q, origin, error, size)) return 0;
        if (!vector3_or_error("hover point", q->point, error, size)) return 0;
        memcpy(m->point, q->point, sizeof m->point);
        return 1;
    case REFERENCE_CIRCLE:
        if (!trajectory_common(m, q, origin, error, size)) return 0;
        if (!positive_or_error("radius", q->radius, "m", error, size)) return 0;
        if (!positive_or_error("speed", q->speed, "m/s", error, size)) return 0;
        if (!vector3_or_error("circle center", q->center, error, size)) return 0;
        if (!finite_or_error("phase0", q->phase0, error, size)) return 0;
        if (q->direction != 1 && q->direction != -1) {
            snprintf(error, size, "direction must be +1 or -1, got %d", q->direction);
            return 0;
        }
        m->radius = q->radius, m->speed = q->speed, m->phase0 = q->phase0;
        memcpy(m->center, q->center, sizeof m->center);
        m->omega = (double)q->direction * q->speed / q->radius; /* signed angular rate [rad/s] */
        return 1;
    case REFERENCE_LINE: {
        if (!vector3_or_error("line start point", q->point, error, size)) return 0;
        if (!vector3_or_error("line end_point", q->end_point, error, size)) return 0;
        if (q->point[0] == q->end_point[0] && q->point[1] == q->end_point[1] && q->point[2] == q->end_point[2]) {
            char text[128];
            list_text(q->point, text, sizeof text);
            snprintf(error, size, "line needs end_point different from point, both are %s", text);
            return 0;
        }
        const double pts[2][3] = {{q->point[0], q->point[1], q->point[2]},
                                  {q->end_point[0], q->end_point[1], q->end_point[2]}};
        return polyline(m, q, origin, pts, 2, error, size);
    }
    case REFERENCE_TRIANGLE:
    case REFERENCE_POLYLINE:
        if (q->n_vertices < 2 || q->n_vertices > REFERENCE_MAX_VERTICES) {
            snprintf(error, size, "n_vertices must be between 2 and %d (the vertices given), got %d",
                     REFERENCE_MAX_VERTICES, q->n_vertices);
            return 0;
        }
        if (q->trajectory == REFERENCE_TRIANGLE && q->n_vertices != 3) {
            snprintf(error, size, "triangle needs n_vertices = 3, got %d (use trajectory 'polyline' for other "
                     "counts)", q->n_vertices);
            return 0;
        }
        return polyline(m, q, origin, (const double (*)[3])q->vertices, q->n_vertices, error, size);
    default:
        snprintf(error, size, "unknown trajectory %d", (int)q->trajectory);
        return 0;
    }
}

int reference_constant(const ReferenceModel *m) {
    return m->kind == REFERENCE_HOVER && m->height.amplitude == 0.0 && m->yaw.amplitude == 0.0;
}

/* PolylinePath.path at tau >= 0 */
static void polyline_path(const ReferenceModel *m, double tau, double p[3], double v[3]) {
    const double s_raw = m->speed * tau;
    const double tol = 1e-12 * py_max(1.0, s_raw);
    double s;
    if (m->repeat == REFERENCE_HOLD) {
        if (s_raw >= m->length - tol) {
            memcpy(p, m->route[m->n_route - 1], 3 * sizeof(double));
            v[0] = v[1] = v[2] = 0.0;
            return;
        }
        s = s_raw;
    } else {
        s = py_mod(s_raw, m->length);
        if (m->length - s <= tol) s = 0.0;
    }
    /* np.searchsorted(cum, s + tol, side="right") - 1: the last point reached, on the last edge at most */
    const double x = s + tol;
    int k = 0;
    while (k + 1 < m->n_route && m->cum[k + 1] <= x) k++;
    if (k > m->n_route - 2) k = m->n_route - 2;
    const double along = s - m->cum[k];
    for (int j = 0; j < 3; j++) {
        p[j] = m->route[k][j] + along * m->unit[k][j];
        v[j] = m->speed * m->unit[k][j];
    }
}

void reference_sample(const ReferenceModel *m, double t, double p[3], double v[3], double a[3], double psi[3]) {
    double tau = t - m->start_time;
    /* a tiny tolerance keeps a start placed on a grid point from flipping with the rounding of k*h */
    const int holding = tau < -1e-12 * py_max(1.0, fabs(t));
    tau = py_max(tau, 0.0);
    const double at = holding ? 0.0 : tau;
    double pv[3] = {0.0, 0.0, 0.0}, vv[3] = {0.0, 0.0, 0.0}, av[3] = {0.0, 0.0, 0.0};
    switch (m->kind) {
    case REFERENCE_HOVER:
        memcpy(pv, m->point, sizeof pv);
        break;
    case REFERENCE_CIRCLE: { /* p = c + r [cos th, sin th, 0], th = phase0 + omega tau */
        const double th = m->phase0 + m->omega * at;
        const double c = cos(th), s = sin(th), r = m->radius, w = m->omega;
        pv[0] = m->center[0] + r * c, pv[1] = m->center[1] + r * s, pv[2] = m->center[2] + 0.0;
        vv[0] = -r * w * s, vv[1] = r * w * c, vv[2] = 0.0;
        av[0] = -r * w * w * c, av[1] = -r * w * w * s, av[2] = 0.0; /* |a| = v^2 / r, towards the centre */
        break;
    }
    default:
        polyline_path(m, at, pv, vv);
        break;
    }
    double h[3], yaw[3];
    sinusoid_evaluate(&m->height, at, h);
    sinusoid_evaluate(&m->yaw, at, yaw);
    p[0] = pv[0], p[1] = pv[1], p[2] = pv[2] + h[0];
    psi[0] = yaw[0];
    if (holding) {
        v[0] = v[1] = v[2] = 0.0;
        a[0] = a[1] = a[2] = 0.0;
        psi[1] = psi[2] = 0.0;
    } else {
        v[0] = vv[0], v[1] = vv[1], v[2] = vv[2] + h[1];
        a[0] = av[0], a[1] = av[1], a[2] = av[2] + h[2];
        psi[1] = yaw[1], psi[2] = yaw[2];
    }
}
