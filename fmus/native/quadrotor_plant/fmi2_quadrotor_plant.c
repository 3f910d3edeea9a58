/* QuadrotorPlantC: the FMI 2.0 co-simulation wrapper of quadrotor_plant_model.c, the native twin of the pythonfmu
 * QuadrotorPlant (fmus/components/quadrotor_plant_fmu.py), on qcs_fmi2_twin.h.
 *
 * The variables are those of modelDescription.xml (the Python FMU's: names, value references, causality,
 * variability, start values). The FMU behaves as the Python shell does: parameters are set freely before
 * fmi2ExitInitializationMode and refused after it (none is tunable); a read in Initialization Mode initializes
 * the model from the parameters set so far, so outputs are valid there; fmi2ExitInitializationMode refuses bad
 * parameters with the Python FMU's one-line message, prefixed "QuadrotorPlantC: ", and the instance stays usable;
 * fmi2DoStep steps the model with the inputs held and publishes the outputs. The parameters' bounds are checked
 * by qp_initialize (in the Python FMU's declaration order), so the table declares none.
 */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{2ffe37be-009c-43b9-ad79-7890366bdc6a}"
#define MODEL "QuadrotorPlantC"
#define N_VR 72
#define TWIN_STATE_MAGIC 0x50514351u /* "QCQP" */
#include "qcs_fmi2_twin.h"
#include "quadrotor_plant_twin.h"

#define TWIN_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#define TWIN_STEP_CAN_FAIL
#include "qcs_fmi2_twin.h"
#include "quadrotor_plant_twin.h"
