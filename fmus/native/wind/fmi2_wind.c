/* WindC: the FMI 2.0 co-simulation wrapper of wind_model.c, the native twin of the pythonfmu Wind
 * (fmus/components/wind_fmu.py): the same variables, checks, messages (prefixed "WindC: "), log (the scales in
 * use, the warnings of a short run or a high altitude) and outputs, the same random stream for a seed. After a
 * step ending at t the outputs are the wind at t; after initialization, at the start time. Tunable in Step Mode:
 * enabled (off, the outputs are zero from the next step while the filters and their noise go on). */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{c523b25f-c4de-4d37-8281-733759de1060}"
#define MODEL "WindC"
#define N_VR 33
#define TWIN_STATE_MAGIC 0x444e5751u /* "QWND" */
#include "qcs_fmi2_twin.h"
#include "wind_twin.h"

/* The shared fmi2SetupExperiment and fmi2DoStep are wrapped: Wind's warnings need the stop time, and a step the
 * discretisation refuses is fmi2Error. They are defined under these names, with internal linkage. */
static fmi2Status wind_twin_setup_experiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                                        fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime);
static fmi2Status wind_twin_do_step(fmi2Component c, fmi2Real currentCommunicationPoint,
                               fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint);
#undef fmi2SetupExperiment
#undef fmi2DoStep
#define fmi2SetupExperiment wind_twin_setup_experiment
#define fmi2DoStep wind_twin_do_step
#define TWIN_DEFINE_FUNCTIONS
#include "qcs_fmi2_twin.h"
#include "wind_twin.h"
#undef fmi2SetupExperiment
#undef fmi2DoStep
#define fmi2SetupExperiment fmi2FullName(fmi2SetupExperiment)
#define fmi2DoStep fmi2FullName(fmi2DoStep)

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    const fmi2Status status = wind_twin_setup_experiment(c, toleranceDefined, tolerance, startTime, stopTimeDefined,
                                                    stopTime);
    if (status == fmi2OK) {
        Values *v = &((Instance *)c)->v;
        v->has_stop = stopTimeDefined != fmi2False;
        v->stop_time = stopTime;
    }
    return status;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    if (c) ((Instance *)c)->v.step_failed = 0;
    const fmi2Status status = wind_twin_do_step(c, currentCommunicationPoint, communicationStepSize,
                                           noSetFMUStatePriorToCurrentPoint);
    return status == fmi2OK && ((Instance *)c)->v.step_failed ? fmi2Error : status;
}
