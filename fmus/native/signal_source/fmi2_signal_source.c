/* SignalSourceC: the FMI 2.0 co-simulation wrapper of signal_source_model.c, the native twin of the pythonfmu
 * SignalSource (fmus/components/signal_source_fmu.py): the same variables (modelDescription.xml), the same
 * parameter checks with the same messages (prefixed "SignalSourceC: "), the same values bit for bit, FMU state
 * get/set/serialize (qcs_fmi2_twin.h). As in the Python shell, the output after a step ending at t is y(t), and
 * y(0) from initialization on (whatever the experiment's start time). */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{4debb9c9-d849-4a2d-a5db-edee91e5ee68}"
#define MODEL "SignalSourceC"
#define N_VR 7
#define TWIN_STATE_MAGIC 0x53535351u /* "QSSS" */
#include "qcs_fmi2_twin.h"
#include "signal_source_twin.h"

#define TWIN_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#include "qcs_fmi2_twin.h"
#include "signal_source_twin.h"
