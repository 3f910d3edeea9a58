/* LinearStateSpaceC: the FMI 2.0 co-simulation wrapper of linear_state_space_model.c, the native twin of the
 * pythonfmu LinearStateSpace (fmus/components/linear_state_space_fmu.py): the same variables
 * (modelDescription.xml), the same parameter checks with the same messages (prefixed "LinearStateSpaceC: "), the
 * same states and outputs bit for bit, FMU state get/set/serialize (the state x and the discretisation with it).
 * The step sequence is the Python shell's: fmi2DoStep advances x over the step with u held, then evaluates
 * y = C x + D u on the same u; in Initialization Mode a read computes the outputs from the parameters and
 * inputs set so far. */
#include <stdint.h>
#include <stdlib.h>

#include "linear_state_space_model.h"

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define LSS_GUID "{a5e04711-edef-4506-9ea4-7272230193cb}"
#define MODEL "LinearStateSpaceC"
#include "qcs_fmi2_common.h"

/* Value references, as in modelDescription.xml (those of the Python LinearStateSpace). */
#define VR_NX 0
#define VR_NU 1
#define VR_NY 2
#define VR_A 3 /* A[i,j]: VR_A + 8 (i-1) + (j-1); B, C, D likewise */
#define VR_B 67
#define VR_C 131
#define VR_D 195
#define VR_X0 259
#define VR_U 267
#define VR_Y 275
#define VR_X 283
#define VR_LAST 290
#define N_REALS (VR_LAST + 1) /* reals[vr] for vr 3..290 */

/* Everything an FMU state holds; plain values, so a state is a copy. */
typedef struct {
    fmi2Integer sizes[3];    /* nx, nu, ny by value reference */
    fmi2Real reals[N_REALS]; /* parameters, inputs and outputs by value reference */
    LssModel model;          /* built at initialization: the state x, Phi and Gamma of the last step size */
    int outputs_stale;       /* in Initialization Mode: something was set since the outputs were computed */
    Phase phase;
    fmi2Real time;
} Values;

QCS_FMI2_INSTANCE_TYPE()

#define STATE_MAGIC 0x53534C51u /* "QLSS" */
static const char *const SIZE_NAMES[3] = {"nx", "nu", "ny"};

static void set_defaults(Values *v) {
    memset(v, 0, sizeof *v);
    for (int s = 0; s < 3; s++) v->sizes[s] = 1;
    v->outputs_stale = 1;
    v->phase = INSTANTIATED;
}

static void update_outputs(Values *v) {
    lss_output(&v->model, v->reals + VR_U, v->reals + VR_Y);
    memcpy(v->reals + VR_X, v->model.x, (size_t)v->model.nx * sizeof(double));
}

/* LinearStateSpace.initialize after FmuShell.check_parameters (nx, nu, ny in 1..8; the matrices have no
 * bounds). */
static int initialize_outputs(Instance *inst) {
    Values *v = &inst->v;
    for (int s = 0; s < 3; s++) {
        const fmi2Integer n = v->sizes[s];
        if (n < 1 || n > LSS_MAX) {
            log_error(inst, MODEL ": parameter %s = %d: must be %s", SIZE_NAMES[s], (int)n, n < 1 ? ">= 1" : "<= 8");
            return 0;
        }
    }
    char why[256];
    const fmi2Real *r = v->reals;
    if (!lss_init(&v->model, v->sizes[0], v->sizes[1], v->sizes[2], r + VR_A, r + VR_B, r + VR_C, r + VR_D,
                  r + VR_X0, why, sizeof why)) {
        log_error(inst, MODEL ": %s", why);
        return 0;
    }
    update_outputs(v);
    v->outputs_stale = 0;
    return 1;
}

QCS_FMI2_OUTPUTS_READY()

/* ------------------------------------------------------------------------- instance */
QCS_FMI2_INITIALIZATION_MODE(LSS_GUID, QCS_NOTHING)

/* ------------------------------------------------------------------------- values */
static const char *real_name(fmi2ValueReference vr, char *out, size_t size) {
    static const struct { char name; int vr; } MATRICES[] = {{'A', VR_A}, {'B', VR_B}, {'C', VR_C}, {'D', VR_D}};
    for (int k = 0; k < 4; k++)
        if (vr >= (fmi2ValueReference)MATRICES[k].vr && vr < (fmi2ValueReference)MATRICES[k].vr + 64) {
            snprintf(out, size, "%c[%u,%u]", MATRICES[k].name, (vr - MATRICES[k].vr) / 8 + 1,
                     (vr - MATRICES[k].vr) % 8 + 1);
            return out;
        }
    if (vr >= VR_X0 && vr < VR_U)
        snprintf(out, size, "x0[%u]", vr - VR_X0 + 1);
    else
        snprintf(out, size, "value reference %u", vr);
    return out;
}

QCS_FMI2_REALS_BY_VR(VR_A, VR_U, VR_Y, VR_LAST, "y[1..8]", real_name)

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetInteger", ANY_PHASE)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++)
        if (vr[j] > VR_NY) {
            log_error(inst, MODEL ": fmi2GetInteger: no Integer variable has value reference %u", vr[j]);
            return fmi2Error;
        }
    if (!outputs_ready(inst)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) value[j] = inst->v.sizes[vr[j]];
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetInteger", BEFORE_STEPPING | IN(STEPPING))) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] > VR_NY) {
            log_error(inst, MODEL ": fmi2SetInteger: no Integer parameter has value reference %u", vr[j]);
            return fmi2Error;
        }
        if (inst->v.phase == STEPPING) {
            log_error(inst, MODEL ": parameter %s is fixed after initialization", SIZE_NAMES[vr[j]]);
            return fmi2Error;
        }
    }
    for (size_t j = 0; j < nvr; j++) inst->v.sizes[vr[j]] = value[j];
    inst->v.outputs_stale = 1;
    return fmi2OK;
}

QCS_FMI2_NO_VARIABLES(Boolean)

QCS_FMI2_NO_VARIABLES(String)

/* ------------------------------------------------------------------------- stepping */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2DoStep", IN(STEPPING))) return fmi2Error;
    char why[256];
    if (!lss_advance(&inst->v.model, inst->v.reals + VR_U, communicationStepSize, why, sizeof why)) {
        log_error(inst, MODEL ": do_step at t=%.9g failed: %s", currentCommunicationPoint, why);
        return fmi2Error;
    }
    update_outputs(&inst->v);
    inst->v.time = currentCommunicationPoint + communicationStepSize;
    return fmi2OK;
}

QCS_FMI2_NO_DERIVATIVES()

QCS_FMI2_STATUS_FUNCTIONS(QCS_NEVER)

/* ------------------------------------------------------------------------- FMU state */
/* A state this binary wrote: its phase known, its model of a size the arrays hold (0 before initialization). */
static int plausible(const Values *v) {
    const int n[3] = {v->model.nx, v->model.nu, v->model.ny};
    for (int s = 0; s < 3; s++)
        if (n[s] < 0 || n[s] > LSS_MAX) return 0;
    return (unsigned)v->phase <= TERMINATED;
}

QCS_FMI2_SERIALIZED_VALUES(STATE_MAGIC, plausible)
