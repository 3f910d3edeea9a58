/* IbvsControllerC as an FMI 3.0 co-simulation FMU (issue 22): ibvs_controller_model.c on qcs_fmi3_twin.h, with
 * the variables and hooks of the FMI 2 wrapper (ibvs_controller_twin.h); its indexed variables are FMI 3 arrays
 * (the model description is generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py). As
 * fmi2_ibvs_controller.c wraps fmi2DoStep, this wraps fmi3DoStep: a step the model refused (off its grid) is
 * fmi3Error with the time kept at the step's start. Not a source of the FMI 2 FMU (build.py leaves fmi3_*.c out). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{b851b71c-04c2-4624-878b-725d430c8e54}"
#define MODEL "IbvsControllerC"
#define N_VR 72
#define TWIN_STATE_MAGIC 0x33564251u /* "QBV3" */
#include "qcs_fmi3_twin.h"
#include "ibvs_controller_twin.h"

/* the header's fmi3DoStep under this name, with internal linkage, called by the fmi3DoStep below */
static fmi3Status qcs_ibvs_twin3_do_step(QCS_TWIN3_DO_STEP_PARAMETERS);
#undef fmi3DoStep
#define fmi3DoStep qcs_ibvs_twin3_do_step
#define TWIN3_DEFINE_FUNCTIONS
#include "qcs_fmi3_twin.h"
#include "ibvs_controller_twin.h"
#undef fmi3DoStep
#define fmi3DoStep fmi3FullName(fmi3DoStep)

fmi3Status fmi3DoStep(QCS_TWIN3_DO_STEP_PARAMETERS) {
    const fmi3Status status = qcs_ibvs_twin3_do_step(QCS_TWIN3_DO_STEP_ARGUMENTS);
    Instance *inst = instance;
    if (status != fmi3OK || !inst->v.step_failed) return status;
    inst->v.time = currentCommunicationPoint;
    if (lastSuccessfulTime) *lastSuccessfulTime = currentCommunicationPoint;
    return fmi3Error;
}
