/* PredictorC as an FMI 3.0 co-simulation FMU (issue 22): predictor_model.c on qcs_fmi3_twin.h, with the
 * variables and hooks of the FMI 2 wrapper (predictor_twin.h); its indexed variables are FMI 3 arrays (the model
 * description is generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py). As fmi2_predictor.c
 * wraps fmi2DoStep, this wraps fmi3DoStep: a step off the grid (or a delay off the host's step) is refused by
 * prepare_step before the header's step. Not a source of the FMI 2 FMU (build.py leaves fmi3_*.c out of it). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{fb4aa5bb-035b-40d7-97ac-d90c071bb81a}"
#define MODEL "PredictorC"
#define N_VR 122
#define TWIN_STATE_MAGIC 0x33525051u /* "QPR3" */
#include "qcs_fmi3_twin.h"
#include "predictor_twin.h"

/* the header's fmi3DoStep under this name, with internal linkage, called by the fmi3DoStep below */
static fmi3Status twin3_do_step_checked(QCS_TWIN3_DO_STEP_PARAMETERS);
#undef fmi3DoStep
#define fmi3DoStep twin3_do_step_checked
#define TWIN3_DEFINE_FUNCTIONS
#include "qcs_fmi3_twin.h"
#include "predictor_twin.h"
#undef fmi3DoStep
#define fmi3DoStep fmi3FullName(fmi3DoStep)

fmi3Status fmi3DoStep(QCS_TWIN3_DO_STEP_PARAMETERS) {
    Instance *inst = instance;
    if (!inst || !phase_allowed(inst, "fmi3DoStep", IN(STEPPING))) return fmi3Error;
    if (!prepare_step(inst, currentCommunicationPoint, communicationStepSize)) {
        if (lastSuccessfulTime) *lastSuccessfulTime = inst->v.time;
        return fmi3Error;
    }
    return twin3_do_step_checked(QCS_TWIN3_DO_STEP_ARGUMENTS);
}
