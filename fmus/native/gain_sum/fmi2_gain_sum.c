/* GainSumC: the FMI 2.0 co-simulation wrapper of gain_sum_model.c, the native twin of the pythonfmu GainSum
 * (fmus/components/gain_sum_fmu.py): the same variables (modelDescription.xml), the same parameter checks with
 * the same messages (prefixed "GainSumC: "), the same outputs bit for bit, FMU state get/set/serialize
 * (qcs_fmi2_twin.h; the variables and hooks in gain_sum_twin.h). The step sequence is the Python shell's:
 * fmi2DoStep evaluates y = K u + c on the inputs held; in Initialization Mode a read computes the outputs from
 * the parameters and inputs set so far. */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{ce2e1180-f772-4911-a246-d498a3812871}"
#define MODEL "GainSumC"
#define N_VR 90
#define TWIN_STATE_MAGIC 0x53474351u /* "QCGS" */
#include "qcs_fmi2_twin.h"
#include "gain_sum_twin.h"

#define TWIN_DEFINE_FUNCTIONS
#define TWIN_NO_TUNABLE_PARAMETERS
#include "qcs_fmi2_twin.h"
#include "gain_sum_twin.h"
