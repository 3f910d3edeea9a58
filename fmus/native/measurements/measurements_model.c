/* The measurements of fmus/models/sensors.py (Section 3.4, "Measurements error"; Section 2.2): the same checks
 * with the same messages, the same operations in the same order (numpy's elementwise float64 arithmetic on the
 * Vicon's 3-vectors, Python floats on the AHRS's six channels), and the same random numbers: one numpy
 * Generator per sensor, default_rng(seed).spawn(2), 3 normals per Vicon sample and 12 per AHRS sample (walk,
 * then noise) when the noise is on. The Python AHRS draws its normals 32 samples at a time; numpy's stream is
 * the same drawn in one call as one by one, so the C model draws them one by one. Every double operation is
 * rounded once (no -ffast-math, no FMA contraction); exp, sqrt, sin, cos and remainder are the libm's, as
 * Python's math module calls them, so every output is bit-identical. */
#include "measurements_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qcs_python_text.h"

#define GRID_TOLERANCE 1e-6 /* fraction of a sample period within which a step boundary is the sample instant */

/* ------------------------------------------------------------------------- checks (sensors._vector, ...) */
/* a Python list of 3 floats, as list.__repr__ writes it */
static void list_repr(const double x[3], char *out, size_t size) {
    char a[40], b[40], c[40];
    py_float_repr(x[0], a, sizeof a);
    py_float_repr(x[1], b, sizeof b);
    py_float_repr(x[2], c, sizeof c);
    snprintf(out, size, "[%s, %s, %s]", a, b, c);
}

/* sensors._vector */
static int vector_or_error(const char *name, const double x[3], int nonnegative, char *error, size_t size) {
    char text[160];
    if (!(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]))) {
        list_repr(x, text, sizeof text);
        snprintf(error, size, "%s must be finite, got %s", name, text);
        return 0;
    }
    if (nonnegative && (x[0] < 0 || x[1] < 0 || x[2] < 0)) {
        list_repr(x, text, sizeof text);
        snprintf(error, size, "%s must be >= 0 (a standard deviation), got %s", name, text);
        return 0;
    }
    return 1;
}

/* sensors._rate */
static int rate_or_error(const char *name, double rate, int allow_zero, char *error, size_t size) {
    if (isfinite(rate) && !(rate < 0) && !(rate == 0 && !allow_zero)) return 1;
    char text[40];
    py_float_repr(rate, text, sizeof text);
    snprintf(error, size, "%s must be %s [Hz], got %s", name, allow_zero ? ">= 0" : "positive", text);
    return 0;
}

/* sensors._time_constant */
static int time_constant_or_error(double tau, char *error, size_t size) {
    if (isfinite(tau) && !(tau < 0)) return 1;
    char text[40];
    py_float_repr(tau, text, sizeof text);
    snprintf(error, size, "velocity_filter_time_constant must be >= 0 [s], got %s", text);
    return 0;
}

/* ------------------------------------------------------------------------- sample clocks (sensors.SampleClock) */
static void clock_start(MeasurementsClock *clock, MeasurementsSensor sensor, double rate, double t0) {
    memset(clock, 0, sizeof *clock);
    clock->sensor = sensor;
    clock->rate = rate;
    clock->t0 = t0;
    clock->index = 0.0;
    clock->last_time = t0;
}

/* SampleClock.due: 1 and the time since the previous sample in *dt when a sample is taken at t, else 0 (hold) */
static int clock_due(MeasurementsClock *clock, double t, double *dt) {
    double stamp;
    if (clock->rate == 0.0) {
        stamp = t;
    } else {
        const double k = floor((t - clock->t0) * clock->rate + GRID_TOLERANCE);
        if (k <= clock->index) return 0;
        clock->index = k;
        const double instant = clock->t0 + k / clock->rate;
        /* on the instant (to rounding of t): stamped with the exact instant, so the interval is exactly 1/rate */
        stamp = fabs(t - instant) * clock->rate <= GRID_TOLERANCE ? instant : t;
    }
    const double interval = stamp - clock->last_time;
    if (interval <= 0.0) return 0;
    clock->last_time = stamp;
    *dt = interval;
    return 1;
}

/* Python's f"{x:g}" */
static void format_g(double x, char *out, size_t size) { snprintf(out, size, "%g", x); }

/* SampleClock.check_step: 1 and the message, once, when step does not divide the sample period */
static int clock_check_step(MeasurementsClock *clock, double step, char *message, size_t size) {
    if (clock->warned || clock->rate == 0.0 || (clock->step_checked && step == clock->checked_step)) return 0;
    const double ratio = 1.0 / (clock->rate * step);
    const double n = nearbyint(ratio); /* Python's round(): half to even, as the default rounding mode */
    if (n >= 1 && fabs(ratio - n) <= GRID_TOLERANCE * ratio) {
        clock->step_checked = 1;
        clock->checked_step = step;
        return 0;
    }
    clock->warned = 1;
    char rate[32], step_text[32], period[32];
    format_g(clock->rate, rate, sizeof rate);
    format_g(step, step_text, sizeof step_text);
    format_g(1.0 / clock->rate, period, sizeof period);
    snprintf(message, size, "%s rate %s Hz: the step %s s does not divide the sample period %s s; each sample is "
             "taken at the first step boundary at or after its instant, so the sampling jitters by up to one step%s",
             clock->sensor == MEASUREMENTS_VICON ? "vicon" : "ahrs", rate, step_text, period,
             step > 1.0 / clock->rate ? " and the effective rate is the step rate" : "");
    return 1;
}

/* ------------------------------------------------------------------------- the sensors */
double measurements_wrap_angle(double angle) {
    if (-M_PI < angle && angle <= M_PI) return angle;
    const double wrapped = remainder(angle, 2.0 * M_PI); /* in [-pi, pi] */
    return wrapped <= -M_PI ? M_PI : wrapped;
}

/* (2.8): the third row of eta_dot = W(eta) omega^b, (sin phi q + cos phi r) / cos theta */
double measurements_yaw_rate(const double eta[3], const double omega[3]) {
    const double phi = eta[0], theta = eta[1];
    const double ctheta = cos(theta);
    return sin(phi) / ctheta * omega[1] + cos(phi) / ctheta * omega[2];
}

/* Vicon._measure: p + std * N(0, 1) per axis (3 draws), or p itself without noise */
static void vicon_measure(MeasurementsModel *m, const double p[3], double out[3]) {
    if (!m->noise) {
        memcpy(out, p, 3 * sizeof out[0]);
        return;
    }
    double z[3];
    for (int i = 0; i < 3; i++) z[i] = qcs_random_standard_normal(&m->vicon_rng);
    for (int i = 0; i < 3; i++) out[i] = p[i] + m->position_std[i] * z[i];
}

/* FilteredDifferentiator.update: v_k = a v_{k-1} + (1 - a) d_k, a = exp(-T / tau) (0 for tau = 0), d_k the
 * backward difference: v = s / (tau s + 1) p exactly under a first-order hold of the samples */
static void filter_update(MeasurementsModel *m, const double p[3], double dt) {
    const double a = m->tau > 0 ? exp(-dt / m->tau) : 0.0;
    for (int i = 0; i < 3; i++) {
        const double derivative = (p[i] - m->p_prev[i]) / dt;
        m->v[i] = a * m->v[i] + (1.0 - a) * derivative;
    }
    memcpy(m->p_prev, p, sizeof m->p_prev);
}

/* Ahrs._measure: eta_m = eta + b_eta + n_eta, omega_m = omega + b_omega + n_omega; b += sigma_rw sqrt(dt) N(0, 1) */
static void ahrs_measure(MeasurementsModel *m, const double eta[3], const double omega[3], double dt) {
    double x[6] = {eta[0], eta[1], eta[2], omega[0], omega[1], omega[2]};
    if (m->noise) {
        double walk[6], white[6];
        for (int i = 0; i < 6; i++) walk[i] = qcs_random_standard_normal(&m->ahrs_rng);
        for (int i = 0; i < 6; i++) white[i] = qcs_random_standard_normal(&m->ahrs_rng);
        const double root = sqrt(dt);
        for (int i = 0; i < 6; i++) m->bias[i] = m->bias[i] + m->walk_std[i] * root * walk[i]; /* Brownian bias */
        for (int i = 0; i < 6; i++) x[i] = x[i] + m->bias[i] + m->noise_std[i] * white[i];
    }
    m->eta_meas[0] = measurements_wrap_angle(x[0]);
    m->eta_meas[1] = x[1];
    m->eta_meas[2] = measurements_wrap_angle(x[2]);
    memcpy(m->omega_meas, x + 3, sizeof m->omega_meas);
}

/* ------------------------------------------------------------------------- the model */
int measurements_build(MeasurementsModel *model, const MeasurementsParameters *q, char *error, size_t size) {
    MeasurementsModel m;
    memset(&m, 0, sizeof m);
    if (q->seed < 0) {
        snprintf(error, size, "seed must be a non-negative integer, got %lld", (long long)q->seed);
        return 0;
    }
    /* Vicon(...), then Ahrs(...), checking in their order */
    if (!rate_or_error("vicon_rate", q->vicon_rate, 0, error, size) ||
        !vector_or_error("position_noise", q->position_noise, 1, error, size) ||
        !time_constant_or_error(q->velocity_filter_time_constant, error, size) ||
        !vector_or_error("v0", q->v0, 0, error, size) ||
        !rate_or_error("ahrs_rate", q->ahrs_rate, 1, error, size) ||
        !vector_or_error("eta_noise", q->eta_noise, 1, error, size) ||
        !vector_or_error("omega_noise", q->omega_noise, 1, error, size) ||
        !vector_or_error("eta_bias", q->eta_bias, 0, error, size) ||
        !vector_or_error("omega_bias", q->omega_bias, 0, error, size) ||
        !vector_or_error("eta_bias_random_walk", q->eta_bias_random_walk, 1, error, size) ||
        !vector_or_error("omega_bias_random_walk", q->omega_bias_random_walk, 1, error, size))
        return 0;
    QcsRandom root, streams[2];
    qcs_random_seed(&root, (uint64_t)q->seed);
    qcs_random_spawn(&root, 2, streams); /* vicon_rng, ahrs_rng = default_rng(seed).spawn(2) */
    m.vicon_rng = streams[0];
    m.ahrs_rng = streams[1];
    m.noise = q->noise != 0;
    memcpy(m.position_std, q->position_noise, sizeof m.position_std);
    m.tau = q->velocity_filter_time_constant;
    memcpy(m.v0, q->v0, sizeof m.v0);
    m.vicon_clock.rate = q->vicon_rate;
    m.ahrs_clock.rate = q->ahrs_rate;
    for (int i = 0; i < 3; i++) {
        m.noise_std[i] = q->eta_noise[i], m.noise_std[3 + i] = q->omega_noise[i];
        m.bias0[i] = q->eta_bias[i], m.bias0[3 + i] = q->omega_bias[i];
        m.walk_std[i] = q->eta_bias_random_walk[i], m.walk_std[3 + i] = q->omega_bias_random_walk[i];
    }
    m.sampled_vicon = m.sampled_ahrs = 1;
    *model = m;
    return 1;
}

int measurements_warnings(const MeasurementsModel *m, char messages[][MEASUREMENTS_MESSAGE], int max) {
    if (max < 1 || !(m->vicon_clock.rate > MEASUREMENTS_VICON_MAX_RATE)) return 0;
    char rate[32], limit[32];
    format_g(m->vicon_clock.rate, rate, sizeof rate);
    format_g(MEASUREMENTS_VICON_MAX_RATE, limit, sizeof limit);
    snprintf(messages[0], MEASUREMENTS_MESSAGE, "vicon_rate %s Hz exceeds the %s Hz of the Vicon system (Section 2.2)",
             rate, limit);
    return 1;
}

void measurements_start(MeasurementsModel *m, double t0, const double p[3], const double eta[3],
                        const double omega[3]) {
    /* Vicon.start: the first sample at t0; the filter starts from v0 (one sample has no derivative) */
    clock_start(&m->vicon_clock, MEASUREMENTS_VICON, m->vicon_clock.rate, t0);
    vicon_measure(m, p, m->p_meas);
    memcpy(m->p_prev, m->p_meas, sizeof m->p_prev);
    memcpy(m->v, m->v0, sizeof m->v);
    memcpy(m->v_meas, m->v, sizeof m->v_meas);
    /* Ahrs.start */
    clock_start(&m->ahrs_clock, MEASUREMENTS_AHRS, m->ahrs_clock.rate, t0);
    for (int i = 0; i < 6; i++) m->bias[i] = m->noise ? m->bias0[i] : 0.0;
    ahrs_measure(m, eta, omega, 0.0);
    m->psi_dot_meas = measurements_yaw_rate(m->eta_meas, m->omega_meas);
}

int measurements_step(MeasurementsModel *m, double t, double step_size, const double p[3], const double eta[3],
                      const double omega[3], char messages[2][MEASUREMENTS_MESSAGE]) {
    int n = 0;
    n += clock_check_step(&m->vicon_clock, step_size, messages[n], MEASUREMENTS_MESSAGE);
    n += clock_check_step(&m->ahrs_clock, step_size, messages[n], MEASUREMENTS_MESSAGE);
    double dt;
    m->sampled_vicon = clock_due(&m->vicon_clock, t, &dt);
    if (m->sampled_vicon) {
        vicon_measure(m, p, m->p_meas);
        filter_update(m, m->p_meas, dt);
        memcpy(m->v_meas, m->v, sizeof m->v_meas);
    }
    m->sampled_ahrs = clock_due(&m->ahrs_clock, t, &dt);
    if (m->sampled_ahrs) {
        ahrs_measure(m, eta, omega, dt);
        m->psi_dot_meas = measurements_yaw_rate(m->eta_meas, m->omega_meas);
    }
    return n;
}

int measurements_valid(const MeasurementsModel *m) {
    const MeasurementsClock *clocks[2] = {&m->vicon_clock, &m->ahrs_clock};
    for (int i = 0; i < 2; i++)
        if ((unsigned)clocks[i]->sensor > MEASUREMENTS_AHRS) return 0;
    return m->vicon_rng.spawn_depth <= QCS_RANDOM_MAX_SPAWN_DEPTH &&
           m->ahrs_rng.spawn_depth <= QCS_RANDOM_MAX_SPAWN_DEPTH;
}
