/* ReferenceC: the FMI 2.0 co-simulation wrapper of reference_model.c, the native twin of the pythonfmu Reference
 * (fmus/components/reference_fmu.py): the same variables, checks, messages (prefixed "ReferenceC: ") and
 * samples. After a step ending at t the outputs are the reference at t; after initialization, at the start
 * time. Tunable in Step Mode: trajectory (a new one starts at the switch, tau = t - max(start_time, t_s)),
 * point and yaw (the time origin kept); the outputs already computed stay until the next step. */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{d52607b4-2b70-4a12-a1f1-cddb8b32c5e4}"
#define MODEL "ReferenceC"
#define N_VR 58
#define TWIN_STATE_MAGIC 0x46455251u /* "QREF" */
#include "qcs_fmi2_twin.h"
#include "reference_twin.h"

#define TWIN_DEFINE_FUNCTIONS
#include "qcs_fmi2_twin.h"
#include "reference_twin.h"
