/* CameraC: the FMI 2.0 co-simulation wrapper of camera_model.c, the native twin of the pythonfmu Camera
 * (fmus/components/camera_fmu.py): the same variables, checks, messages (prefixed "CameraC: ") and frames. Each
 * step takes the image at its end from the pose inputs p, eta as they are then; so does initialization (outputs
 * are valid in Initialization Mode). The pixel noise is numpy's: default_rng(seed).normal(0, pixel_noise) drawn
 * for every point every frame, u before v, point by point, from a generator seeded again at each
 * initialization; the generator is part of the FMU state. */

/* Must equal the guid in modelDescription.xml (the build checks that it appears here). */
#define TWIN_GUID "{fb0fabf3-6b6a-40ba-a200-76f6a43bf817}"
#define MODEL "CameraC"
#define N_VR 220
#define TWIN_STATE_MAGIC 0x4d414351u /* "QCAM" */
#include "qcs_fmi2_twin.h"
#include "camera_twin.h"

#define TWIN_DEFINE_FUNCTIONS
#include "qcs_fmi2_twin.h"
#include "camera_twin.h"
