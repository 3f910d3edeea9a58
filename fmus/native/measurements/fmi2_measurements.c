/* MeasurementsC: the FMI 2.0 co-simulation wrapper of measurements_model.c, the native twin of the pythonfmu
 * Measurements (fmus/components/measurements_fmu.py): the same variables, checks, messages (prefixed
 * "MeasurementsC: "), warnings and samples. Initialization takes the first samples of the inputs at the start
 * time; a step ending at t samples the inputs at t when a Vicon or AHRS instant is due, and between samples the
 * outputs hold. No parameter is tunable. The FMU state holds the random streams: a restored run draws the
 * same numbers again. */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{b6106d92-a296-4420-8414-d07803c3ec44}"
#define MODEL "MeasurementsC"
#define N_VR 51
#define TWIN_STATE_MAGIC 0x53414d51u /* "QMAS" */
#include "qcs_fmi2_twin.h"
#include "measurements_twin.h"

#define TWIN_DEFINE_FUNCTIONS
#include "qcs_fmi2_twin.h"
#include "measurements_twin.h"
