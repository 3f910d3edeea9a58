/* WindC as an FMI 3.0 co-simulation FMU (issue 22): wind_model.c on qcs_fmi3_twin.h, with the variables and
 * hooks of the FMI 2 wrapper (wind_twin.h); its indexed variables are FMI 3 arrays (the model description is
 * generated from modelDescription.xml by orchestrator/fmi/fmi3_description.py). As fmi2_wind.c wraps
 * fmi2SetupExperiment and fmi2DoStep, this wraps their FMI 3 counterparts: fmi3EnterInitializationMode passes
 * the stop time for Wind's warning of a run too short, and a step the discretisation refuses is fmi3Error.
 * Not a source of the FMI 2 FMU (orchestrator/fmi/build.py leaves fmi3_*.c out of it). */

/* The instantiation token of the generated FMI 3 model description: the FMI 2 guid, the model being the same. */
#define TWIN_GUID "{c523b25f-c4de-4d37-8281-733759de1060}"
#define MODEL "WindC"
#define N_VR 33
#define TWIN_STATE_MAGIC 0x334e5751u /* "QWN3" */
#include "qcs_fmi3_twin.h"
#include "wind_twin.h"

/* the header's functions under these names, with internal linkage, called by the wrappers below */
static fmi3Status wind_twin3_enter_initialization_mode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime);
static fmi3Status wind_twin3_do_step(QCS_TWIN3_DO_STEP_PARAMETERS);
#undef fmi3EnterInitializationMode
#undef fmi3DoStep
#define fmi3EnterInitializationMode wind_twin3_enter_initialization_mode
#define fmi3DoStep wind_twin3_do_step
#define TWIN3_DEFINE_FUNCTIONS
#include "qcs_fmi3_twin.h"
#include "wind_twin.h"
#undef fmi3EnterInitializationMode
#undef fmi3DoStep
#define fmi3EnterInitializationMode fmi3FullName(fmi3EnterInitializationMode)
#define fmi3DoStep fmi3FullName(fmi3DoStep)

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined, fmi3Float64 tolerance,
                                       fmi3Float64 startTime, fmi3Boolean stopTimeDefined, fmi3Float64 stopTime) {
    const fmi3Status status = wind_twin3_enter_initialization_mode(instance, toleranceDefined, tolerance, startTime,
                                                                   stopTimeDefined, stopTime);
    if (status == fmi3OK) {
        Values *v = &((Instance *)instance)->v;
        v->has_stop = stopTimeDefined != fmi3False;
        v->stop_time = stopTime;
    }
    return status;
}

fmi3Status fmi3DoStep(QCS_TWIN3_DO_STEP_PARAMETERS) {
    if (instance) ((Instance *)instance)->v.step_failed = 0;
    const fmi3Status status = wind_twin3_do_step(QCS_TWIN3_DO_STEP_ARGUMENTS);
    return status == fmi3OK && ((Instance *)instance)->v.step_failed ? fmi3Error : status;
}
