/* GainSumC: the FMI 2.0 co-simulation wrapper of gain_sum_model.c, the native twin of the pythonfmu GainSum
 * (fmus/components/gain_sum_fmu.py): the same variables (modelDescription.xml), the same parameter checks with
 * the same messages (prefixed "GainSumC: "), the same outputs bit for bit, FMU state get/set/serialize.
 * The step sequence is the Python shell's: fmi2DoStep evaluates y = K u + c on the inputs held; in
 * Initialization Mode a read computes the outputs from the parameters and inputs set so far. */
#include <stdint.h>
#include <stdlib.h>

#include "gain_sum_model.h"

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define GAIN_SUM_GUID "{ce2e1180-f772-4911-a246-d498a3812871}"
#define MODEL "GainSumC"
#include "qcs_fmi2_common.h"

/* Value references, as in modelDescription.xml (those of the Python GainSum). */
#define VR_NU 0
#define VR_NY 1
#define VR_K 2 /* K[i,j]: VR_K + 8 (i-1) + (j-1) */
#define VR_C 66
#define VR_U 74
#define VR_Y 82
#define VR_LAST 89
#define N_REALS (VR_LAST + 1) /* reals[vr] for vr 2..89 */

/* Everything an FMU state holds; plain values, so a state is a copy. */
typedef struct {
    fmi2Integer nu, ny;
    fmi2Real reals[N_REALS]; /* parameters, inputs and outputs by value reference */
    GainSumModel model;      /* built at initialization */
    int outputs_stale;       /* in Initialization Mode: something was set since the outputs were computed */
    Phase phase;
    fmi2Real time;
} Values;

QCS_FMI2_INSTANCE_TYPE()

#define STATE_MAGIC 0x53474351u /* "QCGS" */

static void set_defaults(Values *v) {
    memset(v, 0, sizeof *v);
    v->nu = 1;
    v->ny = 1;
    v->outputs_stale = 1;
    v->phase = INSTANTIATED;
}

static void update_outputs(Values *v) { gain_sum_output(&v->model, v->reals + VR_U, v->reals + VR_Y); }

/* GainSum.initialize after FmuShell.check_parameters (nu, ny in 1..8; K and c have no bounds). */
static int initialize_outputs(Instance *inst) {
    Values *v = &inst->v;
    static const struct { const char *name; int vr; } SIZES[] = {{"nu", VR_NU}, {"ny", VR_NY}};
    for (size_t s = 0; s < 2; s++) {
        const fmi2Integer n = SIZES[s].vr == VR_NU ? v->nu : v->ny;
        if (n < 1 || n > 8) {
            log_error(inst, MODEL ": parameter %s = %d: must be %s", SIZES[s].name, (int)n, n < 1 ? ">= 1" : "<= 8");
            return 0;
        }
    }
    char why[256];
    if (!gain_sum_init(&v->model, v->nu, v->ny, v->reals + VR_K, v->reals + VR_C, why, sizeof why)) {
        log_error(inst, MODEL ": %s", why);
        return 0;
    }
    update_outputs(v);
    v->outputs_stale = 0;
    return 1;
}

QCS_FMI2_OUTPUTS_READY()

/* ------------------------------------------------------------------------- instance */
QCS_FMI2_INITIALIZATION_MODE(GAIN_SUM_GUID, QCS_NOTHING)

/* ------------------------------------------------------------------------- values */
static const char *real_name(fmi2ValueReference vr, char *out, size_t size) {
    if (vr >= VR_K && vr < VR_C)
        snprintf(out, size, "K[%u,%u]", (vr - VR_K) / 8 + 1, (vr - VR_K) % 8 + 1);
    else if (vr >= VR_C && vr < VR_U)
        snprintf(out, size, "c[%u]", vr - VR_C + 1);
    else
        snprintf(out, size, "value reference %u", vr);
    return out;
}

QCS_FMI2_REALS_BY_VR(VR_K, VR_U, VR_Y, VR_LAST, "y[1..8]", real_name)

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2GetInteger", ANY_PHASE)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++)
        if (vr[j] != VR_NU && vr[j] != VR_NY) {
            log_error(inst, MODEL ": fmi2GetInteger: no Integer variable has value reference %u", vr[j]);
            return fmi2Error;
        }
    if (!outputs_ready(inst)) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) value[j] = vr[j] == VR_NU ? inst->v.nu : inst->v.ny;
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2SetInteger", BEFORE_STEPPING | IN(STEPPING))) return fmi2Error;
    for (size_t j = 0; j < nvr; j++) {
        if (vr[j] != VR_NU && vr[j] != VR_NY) {
            log_error(inst, MODEL ": fmi2SetInteger: no Integer parameter has value reference %u", vr[j]);
            return fmi2Error;
        }
        if (inst->v.phase == STEPPING) {
            log_error(inst, MODEL ": parameter %s is fixed after initialization", vr[j] == VR_NU ? "nu" : "ny");
            return fmi2Error;
        }
    }
    for (size_t j = 0; j < nvr; j++) *(vr[j] == VR_NU ? &inst->v.nu : &inst->v.ny) = value[j];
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
    update_outputs(&inst->v);
    inst->v.time = currentCommunicationPoint + communicationStepSize;
    return fmi2OK;
}

QCS_FMI2_NO_DERIVATIVES()

QCS_FMI2_STATUS_FUNCTIONS(QCS_NEVER)

/* ------------------------------------------------------------------------- FMU state */
/* A state this binary wrote: its phase known, its model of a size the arrays hold (0 before initialization). */
static int plausible(const Values *v) {
    return (unsigned)v->phase <= TERMINATED && v->model.nu >= 0 && v->model.nu <= GAIN_SUM_NU_MAX &&
           v->model.ny >= 0 && v->model.ny <= GAIN_SUM_NY_MAX;
}

QCS_FMI2_SERIALIZED_VALUES(STATE_MAGIC, plausible)
