/* IbvsControllerC: the FMI 2.0 co-simulation wrapper of ibvs_controller_model.c, the native twin of the pythonfmu
 * IbvsController (fmus/components/ibvs_controller_fmu.py): the same variables, checks, messages (prefixed
 * "IbvsControllerC: ") and outputs. As in the Python FMU the grid is that of the first fmi2DoStep
 * (canHandleVariableCommunicationStepSize="false"): initialization computes the outputs on a provisional grid
 * (they do not depend on it), the first step builds the controller again on the host's step from the same first
 * sample, and a later step of another size is refused. Each step integrates z over [t, t + h] with the control
 * and psi_dot held from t, then samples the inputs at t + h. Tunable in Step Mode: predictor_enabled (z runs
 * either way). */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{b851b71c-04c2-4624-878b-725d430c8e54}"
#define MODEL "IbvsControllerC"
#define N_VR 72
#define TWIN_STATE_MAGIC 0x53564251u /* "QBVS" */
#include "qcs_fmi2_twin.h"
#include "ibvs_controller_twin.h"

/* The table-driven fmi2DoStep of qcs_fmi2_twin.h cannot fail; this FMU's can (a step off its grid), so the
 * header's is compiled under another name and called by the fmi2DoStep at the end of this file. */
#undef fmi2DoStep
#define fmi2DoStep qcs_ibvs_twin_do_step
#define TWIN_DEFINE_FUNCTIONS
#include "qcs_fmi2_twin.h"
#include "ibvs_controller_twin.h"
#undef fmi2DoStep
#define fmi2DoStep fmi2FullName(fmi2DoStep)

/* fmi2DoStep: the header's, reporting fmi2Error when the step was refused (the time stays at its start) */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    const fmi2Status status = qcs_ibvs_twin_do_step(c, currentCommunicationPoint, communicationStepSize,
                                                    noSetFMUStatePriorToCurrentPoint);
    Instance *inst = c;
    if (status != fmi2OK || !inst->v.step_failed) return status;
    inst->v.time = currentCommunicationPoint;
    return fmi2Error;
}
