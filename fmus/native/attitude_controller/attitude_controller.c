/* AttitudeControllerC: the inner loop of fmus/components/attitude_controller_fmu.py (model math in
 * fmus/models/attitude_pid.py) as a native FMI 2.0 co-simulation FMU, for a real-time target.
 *
 * Same variables (names, value references, causality, variability, start values, units, bounds), the same
 * parameter checks with the same one-line messages (prefixed "AttitudeControllerC: "), the same equations in
 * the same floating-point order as the Python floats path:
 *   e_eta   = wrap(eta - eta_d)                      (yaw wrapped; every axis, as the Python model does)
 *   e_omega = W(phi, theta) omega - eta_dot_d          (2.8), Section 3.3.2
 *   tau_bar = -k_p e_eta - k_i int(e_eta) - k_d e_omega + eta_ddot_d       (3.15), (4.41a)
 * then, by torque_mode: pd_feedforward (tau = tau_bar, Section 3.4), simplified (tau = J tau_bar, Section 3.5),
 * virtual_control (tau solved from tau_bar = W_dot w + W J^-1 (-w x Jw + tau), Section 3.3.2); torque limits
 * by clamping; anti-windup by conditional integration of the held step and the clamp +-integral_limit.
 * The step sequence is the Python shell's: fmi2DoStep integrates over the step with the inputs held, then
 * evaluates tau on the same inputs; outputs are computed in Initialization Mode from the inputs set so far.
 *
 * Bitwise with the Python model where it computes on Python floats (pd_feedforward, simplified): every
 * operation below is the one CPython performs, in its order (its float % and min/max included), and sin,
 * cos, tan come from the same libm. virtual_control solves its 3x3 system there with portable_linalg's
 * elimination (dividing by the pivot, where this LU multiplies by its reciprocal): agreement to rounding.
 * x86-64 SSE2 arithmetic without -ffast-math and without FMA contraction (the build does not target FMA):
 * each double operation is rounded once, as in CPython.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define ATTITUDE_GUID "{3b8f6d52-9c1e-4a7b-b0d4-6e2a91c5f873}"
#define MODEL "AttitudeControllerC"
#include "qcs_fmi2_common.h"
#include "qcs_python_text.h" /* Python's float %, min, max and repr */

/* Value references, as in modelDescription.xml (those of the Python AttitudeController). */
#define VR_TORQUE_MODE 0
#define VR_J 1              /* J[1..3]: 1..3 */
#define VR_KP 4
#define VR_KI 7
#define VR_KD 10
#define VR_INTEGRAL_LIMIT 13
#define VR_TORQUE_LIMIT 16
#define VR_ETA 19
#define VR_OMEGA 22
#define VR_ETA_D 25
#define VR_ETA_D_DOT 28
#define VR_ETA_D_DDOT 31
#define VR_TAU 34
#define VR_LAST 36
#define N_REALS (VR_LAST + 1) /* reals[vr] for vr 1..36; reals[0] unused (the String) */

#define MAX_MODE_LENGTH 127

typedef enum { VIRTUAL_CONTROL, SIMPLIFIED, PD_FEEDFORWARD, N_MODES } Mode;
/* fmus.models.attitude_pid.TORQUE_MODES, in its order (the refusal lists them so) */
static const char *MODE_NAMES[] = {"virtual_control", "simplified", "pd_feedforward"};

/* Everything an FMU state holds; plain values, so a state is a memcpy. */
typedef struct {
    fmi2Real reals[N_REALS]; /* parameters, inputs and tau by value reference */
    char torque_mode[MAX_MODE_LENGTH + 1];
    /* the model built at initialization (AttitudePid) */
    Mode mode;
    fmi2Real integral_limit[3], torque_limit[3]; /* 0 -> inf */
    fmi2Real integral[3];
    fmi2Real saturated[3]; /* sign of the torque limit hit at the last evaluation */
    int outputs_stale;     /* in Initialization Mode: something was set since the outputs were computed */
    Phase phase;
    fmi2Real time;
} Values;

QCS_FMI2_INSTANCE_TYPE()

#define STATE_MAGIC 0x43544151u /* "QATC" */

static void set_defaults(Values *v) {
    memset(v, 0, sizeof *v);
    strcpy(v->torque_mode, "pd_feedforward");
    const fmi2Real J[3] = {0.03, 0.03, 0.05};
    for (int i = 0; i < 3; i++) {
        v->reals[VR_J + i] = J[i];
        v->reals[VR_KP + i] = 4.0;
        v->reals[VR_KD + i] = 1.2;
    }
    v->outputs_stale = 1;
    v->phase = INSTANTIATED;
}

static double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

static double wrap(double a, double b) {
    const double pi = M_PI, two_pi = 2.0 * M_PI;
    return py_mod(a - b + pi, two_pi) - pi;
}

/* ------------------------------------------------------------------------- parameters */
/* fmus.shell.FmuShell.check_parameters in declaration order: torque_mode, J (> 0), kp, ki, kd,
 * integral_limit, torque_limit (>= 0); the first violation is logged and refuses initialization. */
static int check_parameters(Instance *inst) {
    const Values *v = &inst->v;
    int mode_known = 0;
    for (int m = 0; m < N_MODES; m++) mode_known |= strcmp(v->torque_mode, MODE_NAMES[m]) == 0;
    if (!mode_known) {
        char text[2 * MAX_MODE_LENGTH + 16];
        py_str_repr(v->torque_mode, text, sizeof text);
        log_error(inst, MODEL ": parameter torque_mode = %s: allowed values are %s, %s, %s", text, MODE_NAMES[0],
                  MODE_NAMES[1], MODE_NAMES[2]);
        return 0;
    }
    static const struct { const char *name; int vr; int exclusive; } ARRAYS[] = {
        {"J", VR_J, 1}, {"kp", VR_KP, 0}, {"ki", VR_KI, 0}, {"kd", VR_KD, 0},
        {"integral_limit", VR_INTEGRAL_LIMIT, 0}, {"torque_limit", VR_TORQUE_LIMIT, 0}};
    for (size_t a = 0; a < sizeof ARRAYS / sizeof ARRAYS[0]; a++) {
        for (int i = 0; i < 3; i++) {
            const double x = v->reals[ARRAYS[a].vr + i];
            const char *requirement = NULL;
            if (isnan(x)) requirement = "must be a number";
            else if (ARRAYS[a].exclusive && !(x > 0.0)) requirement = "must be > 0";
            else if (!(x >= 0.0)) requirement = "must be >= 0";
            if (requirement) {
                char text[64];
                py_format_value(x, text, sizeof text);
                log_error(inst, MODEL ": parameter %s[%d] = %s: %s", ARRAYS[a].name, i + 1, text, requirement);
                return 0;
            }
        }
    }
    return 1;
}

/* ------------------------------------------------------------------------- the model */
/* AttitudePid._errors_floats: e_eta = wrap(eta - eta_d), e_omega = W w - eta_dot_d (2.8), Section 3.3.2. */
static void errors(const double *r, double e[3], double w[3]) {
    const double *eta = r + VR_ETA, *omega = r + VR_OMEGA, *eta_d = r + VR_ETA_D, *eta_d_dot = r + VR_ETA_D_DOT;
    const double phi = eta[0], theta = eta[1], psi = eta[2];
    e[0] = wrap(phi, eta_d[0]);
    e[1] = wrap(theta, eta_d[1]);
    e[2] = wrap(psi, eta_d[2]);
    const double sphi = sin(phi), cphi = cos(phi), ttheta = tan(theta), ctheta = cos(theta);
    const double wx = omega[0], wy = omega[1], wz = omega[2];
    w[0] = wx + sphi * ttheta * wy + cphi * ttheta * wz - eta_d_dot[0];
    w[1] = cphi * wy - sphi * wz - eta_d_dot[1];
    w[2] = sphi / ctheta * wy + cphi / ctheta * wz - eta_d_dot[2];
}

/* AttitudePid._torque_from_virtual: solve tau_bar + E3 eta_ddot_d = W_dot w + W J^-1 (-w x Jw + tau) for tau
 * (Section 3.3.2), with W and dW/dt from (2.8); W omega_dot = accel - W_dot w by LU with partial pivoting. */
static void torque_from_virtual(const Values *v, const double accel[3], double tau[3]) {
    const double *r = v->reals, *omega = r + VR_OMEGA;
    const double phi = r[VR_ETA], theta = r[VR_ETA + 1];
    const double sp = sin(phi), cp = cos(phi), tt = tan(theta), ct = cos(theta);
    double W[3][3] = {{1.0, sp * tt, cp * tt}, {0.0, cp, -sp}, {0.0, sp / ct, cp / ct}};
    double rates[3];
    for (int i = 0; i < 3; i++) rates[i] = W[i][0] * omega[0] + W[i][1] * omega[1] + W[i][2] * omega[2];
    const double phi_dot = rates[0], theta_dot = rates[1];
    const double sec2 = 1.0 / (ct * ct);
    const double W_dot[3][3] = {
        {0.0, cp * tt * phi_dot + sp * sec2 * theta_dot, -sp * tt * phi_dot + cp * sec2 * theta_dot},
        {0.0, -sp * phi_dot, -cp * phi_dot},
        {0.0, (cp * phi_dot + sp * tt * theta_dot) / ct, (-sp * phi_dot + cp * tt * theta_dot) / ct}};
    double b[3];
    for (int i = 0; i < 3; i++)
        b[i] = accel[i] - (W_dot[i][0] * omega[0] + W_dot[i][1] * omega[1] + W_dot[i][2] * omega[2]);
    /* LU with partial pivoting (LAPACK dgetf2's order: the first largest pivot, the column scaled by its
     * reciprocal, a rank-1 update), then the unit-lower and upper triangular solves */
    int perm[3] = {0, 1, 2};
    for (int k = 0; k < 3; k++) {
        int p = k;
        for (int i = k + 1; i < 3; i++)
            if (fabs(W[i][k]) > fabs(W[p][k])) p = i;
        if (p != k) {
            for (int j = 0; j < 3; j++) {
                const double t = W[k][j];
                W[k][j] = W[p][j];
                W[p][j] = t;
            }
            const int t = perm[k];
            perm[k] = perm[p];
            perm[p] = t;
        }
        if (W[k][k] != 0.0) {
            const double reciprocal = 1.0 / W[k][k];
            for (int i = k + 1; i < 3; i++) W[i][k] *= reciprocal;
        }
        for (int i = k + 1; i < 3; i++)
            for (int j = k + 1; j < 3; j++) W[i][j] -= W[i][k] * W[k][j];
    }
    double x[3] = {b[perm[0]], b[perm[1]], b[perm[2]]};
    for (int k = 0; k < 3; k++)
        for (int i = k + 1; i < 3; i++) x[i] -= x[k] * W[i][k];
    for (int k = 2; k >= 0; k--) {
        x[k] /= W[k][k];
        for (int i = 0; i < k; i++) x[i] -= x[k] * W[i][k];
    }
    /* tau = J omega_dot + w x J w, J = diag(J) as the 3x3 matrix numpy multiplies */
    const double *Jd = r + VR_J;
    const double J[3][3] = {{Jd[0], 0.0, 0.0}, {0.0, Jd[1], 0.0}, {0.0, 0.0, Jd[2]}};
    double Jw[3], Jx[3];
    for (int i = 0; i < 3; i++) {
        Jw[i] = J[i][0] * omega[0] + J[i][1] * omega[1] + J[i][2] * omega[2];
        Jx[i] = J[i][0] * x[0] + J[i][1] * x[1] + J[i][2] * x[2];
    }
    tau[0] = Jx[0] + (omega[1] * Jw[2] - omega[2] * Jw[1]);
    tau[1] = Jx[1] + (omega[2] * Jw[0] - omega[0] * Jw[2]);
    tau[2] = Jx[2] + (omega[0] * Jw[1] - omega[1] * Jw[0]);
}

/* AttitudePid.torque: tau from the current inputs and integral; records which limits were hit. */
static void evaluate_torque(Values *v) {
    double *r = v->reals;
    const double *kp = r + VR_KP, *ki = r + VR_KI, *kd = r + VR_KD, *f = r + VR_ETA_D_DDOT;
    double e[3], w[3], tau[3];
    errors(r, e, w);
    const double *s = v->integral;
    for (int i = 0; i < 3; i++) tau[i] = -kp[i] * e[i] - ki[i] * s[i] - kd[i] * w[i] + f[i]; /* (3.15), (4.41a) */
    if (v->mode == VIRTUAL_CONTROL) {
        double accel[3];
        memcpy(accel, tau, sizeof accel);
        torque_from_virtual(v, accel, tau);
    } else if (v->mode == SIMPLIFIED) { /* tau^b ~ J tau_bar, J = diag(J) with its zeros multiplied */
        const double *Jd = r + VR_J;
        const double J[3][3] = {{Jd[0], 0.0, 0.0}, {0.0, Jd[1], 0.0}, {0.0, 0.0, Jd[2]}};
        double t[3];
        for (int i = 0; i < 3; i++) t[i] = J[i][0] * tau[0] + J[i][1] * tau[1] + J[i][2] * tau[2];
        memcpy(tau, t, sizeof t);
    } /* else pd_feedforward: the Section 3.4 inner loop, gains in N m per rad and per rad/s */
    for (int i = 0; i < 3; i++) {
        const double l = v->torque_limit[i];
        const double limited = py_min(py_max(tau[i], -l), l);
        v->saturated[i] = sign_of(tau[i] - limited);
        r[VR_TAU + i] = limited;
    }
}

/* AttitudePid.advance: integrate e_eta over a held step (conditional integration as anti-windup); with ki = 0
 * on every axis the integral does not enter (3.15) and stays 0, as in the Python model. */
static void advance(Values *v, double h) {
    const double *eta = v->reals + VR_ETA, *eta_d = v->reals + VR_ETA_D, *ki = v->reals + VR_KI;
    if (ki[0] == 0.0 && ki[1] == 0.0 && ki[2] == 0.0) return;
    for (int i = 0; i < 3; i++) {
        const double lim = v->integral_limit[i];
        const double e = wrap(eta[i], eta_d[i]);
        /* integrating e grows -ki*integral in the direction -sign(e); skip where that pushes into a limit */
        if (v->saturated[i] == 0.0 || sign_of(-e) != v->saturated[i])
            v->integral[i] = py_min(py_max(v->integral[i] + h * e, -lim), lim);
        else
            v->integral[i] = py_min(py_max(v->integral[i], -lim), lim);
    }
}

/* AttitudeController.initialize: the model afresh from the parameters, outputs from the current inputs. */
static int initialize_outputs(Instance *inst) {
    if (!check_parameters(inst)) return 0;
    Values *v = &inst->v;
    for (int m = 0; m < N_MODES; m++)
        if (strcmp(v->torque_mode, MODE_NAMES[m]) == 0) v->mode = (Mode)m;
    for (int i = 0; i < 3; i++) {
        const double a = v->reals[VR_INTEGRAL_LIMIT + i], b = v->reals[VR_TORQUE_LIMIT + i];
        v->integral_limit[i] = a > 0 ? a : INFINITY; /* 0 = none */
        v->torque_limit[i] = b > 0 ? b : INFINITY;
        v->integral[i] = 0.0;
        v->saturated[i] = 0.0;
    }
    evaluate_torque(v);
    v->outputs_stale = 0;
    return 1;
}

QCS_FMI2_OUTPUTS_READY()

/* ------------------------------------------------------------------------- instance */
QCS_FMI2_INITIALIZATION_MODE(ATTITUDE_GUID, QCS_NOTHING)

/* ------------------------------------------------------------------------- values */
static const char *real_name(fmi2ValueReference vr, char *out, size_t size) {
    static const struct { const char *name; int vr; } BASES[] = {
        {"J", VR_J}, {"kp", VR_KP}, {"ki", VR_KI}, {"kd", VR_KD}, {"integral_limit", VR_INTEGRAL_LIMIT},
        {"torque_limit", VR_TORQUE_LIMIT}, {"eta", VR_ETA}, {"omega", VR_OMEGA}, {"eta_d", VR_ETA_D},
        {"eta_d_dot", VR_ETA_D_DOT}, {"eta_d_ddot", VR_ETA_D_DDOT}, {"tau", VR_TAU}};
    for (size_t b = 0; b < sizeof BASES / sizeof BASES[0]; b++)
        if (vr >= (fmi2ValueReference)BASES[b].vr && vr < (fmi2ValueReference)BASES[b].vr + 3) {
            snprintf(out, size, "%s[%u]", BASES[b].name, vr - BASES[b].vr + 1);
            return out;
        }
    return "?";
}

QCS_FMI2_REALS_BY_VR(VR_J, VR_ETA, VR_TAU, VR_LAST, "tau[1..3]", real_name)

QCS_FMI2_NO_VARIABLES(Integer)

QCS_FMI2_NO_VARIABLES(Boolean)

QCS_FMI2_ONE_STRING_PARAMETER(VR_TORQUE_MODE, torque_mode, "torque_mode", MAX_MODE_LENGTH, MODE_NAMES, N_MODES)

/* ------------------------------------------------------------------------- stepping */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2DoStep", IN(STEPPING))) return fmi2Error;
    advance(&inst->v, communicationStepSize);
    evaluate_torque(&inst->v);
    inst->v.time = currentCommunicationPoint + communicationStepSize;
    return fmi2OK;
}

QCS_FMI2_NO_DERIVATIVES()

QCS_FMI2_STATUS_FUNCTIONS(QCS_NEVER) /* the inner loop never asks to stop */

/* ------------------------------------------------------------------------- FMU state */
/* A state this binary wrote: its phase and torque mode known, its torque_mode text terminated. */
static int plausible(const Values *v) {
    return (unsigned)v->phase <= TERMINATED && (unsigned)v->mode < N_MODES &&
           memchr(v->torque_mode, '\0', sizeof v->torque_mode) != NULL;
}

QCS_FMI2_SERIALIZED_VALUES(STATE_MAGIC, plausible)
