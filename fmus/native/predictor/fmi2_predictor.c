/* PredictorC: the FMI 2.0 co-simulation wrapper of predictor_model.c, the native twin of the pythonfmu Predictor
 * (fmus/components/predictor_fmu.py): the same variables, checks, messages (prefixed "PredictorC: ") and outputs.
 * Each step integrates z over [t, t + h] with psi_dot, u and a_d as they are at t, then samples p_D, v_D, psi, p_d,
 * v_d and computes the outputs at t + h; outputs are valid in Initialization Mode (computed on a provisional grid,
 * the model rebuilt on the host's grid from the same first sample at the first step, as the Python shell's
 * follow_host_grid does). enabled (DLY_PRED_ON) is tunable in Step Mode, from the next step on. */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{fb4aa5bb-035b-40d7-97ac-d90c071bb81a}"
#define MODEL "PredictorC"
#define N_VR 122
#define TWIN_STATE_MAGIC 0x44525051u /* "QPRD" */
#include "qcs_fmi2_twin.h"
#include "predictor_twin.h"

/* The twin header's fmi2DoStep cannot refuse a step; this FMU's can (a step off its grid, a delay off the host's
 * step): the header's is compiled under another name, with internal linkage, and called by the fmi2DoStep below
 * once the step is checked. */
#undef fmi2DoStep
#define fmi2DoStep twin_do_step_checked
static fmi2Status twin_do_step_checked(fmi2Component c, fmi2Real currentCommunicationPoint,
                                       fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint);
#define TWIN_DEFINE_FUNCTIONS
#include "qcs_fmi2_twin.h"
#include "predictor_twin.h"
#undef fmi2DoStep
#define fmi2DoStep fmi2FullName(fmi2DoStep)

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    Instance *inst = c;
    if (!inst || !phase_allowed(inst, "fmi2DoStep", IN(STEPPING))) return fmi2Error;
    if (!prepare_step(inst, currentCommunicationPoint, communicationStepSize)) return fmi2Error;
    return twin_do_step_checked(c, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint);
}
