/* The downward perspective camera of fmus/models/camera.py in C, without FMI: projection (2.10), field of view,
 * virtual image plane (2.14), image moments (2.16), features q (2.17) and orientation alpha, the interaction
 * matrix (2.11), the desired features from an image or a level pose. The conventions are the Python module's
 * (NED, ZYX angles, camera frame = body frame by default). The pixel noise is drawn by the caller (the FMI 2
 * wrapper fmi2_camera.c, from numpy's stream) and passed in, so this model draws nothing. */
#ifndef CAMERA_MODEL_H
#define CAMERA_MODEL_H

#include <stddef.h>

#define CAMERA_MAX_POINTS 8

/* camera_fmu.Camera's desired_mode values, in their order (NULL-terminated) */
extern const char *const CAMERA_DESIRED_MODE_NAMES[];
typedef enum { CAMERA_DESIRED_IMAGE, CAMERA_DESIRED_POSE } CameraDesiredMode;

/* The Camera FMU's parameters (rows 1..n of points and desired_image are used). */
typedef struct {
    int n;
    double points[CAMERA_MAX_POINTS][3];
    CameraDesiredMode desired_mode;
    double desired_image[CAMERA_MAX_POINTS][2];
    double desired_p[3], desired_psi;
    double focal_length, principal_point[2], pixel_ratio, image_size[2];
    double offset[3], r_bc[3][3];
    double pixel_noise;
} CameraParameters;

/* A built camera (plain values): its parameters, the desired features and the features held from the last
 * valid frame. */
typedef struct {
    CameraParameters c;
    double m_star, q_star[3], alpha_star, z_star; /* DesiredFeatures */
    double q[3], alpha;
} CameraModel;

/* One frame (CameraMeasurement), each per-point array over the n points. */
typedef struct {
    double u[CAMERA_MAX_POINTS], v[CAMERA_MAX_POINTS];
    double y[CAMERA_MAX_POINTS][2], yv[CAMERA_MAX_POINTS][2], depth[CAMERA_MAX_POINTS];
    int visible[CAMERA_MAX_POINTS], n_visible, valid;
    double q[3], alpha;
} CameraFrame;

/* Camera.initialize up to the model: the desired features and CameraModel's checks; 1, or 0 with the Python
 * ValueError text in error. */
int camera_build(CameraModel *model, const CameraParameters *parameters, char *error, size_t size);

/* CameraModel.measure at the pose p, eta; noise: NULL (no noise) or n rows of the pixel noise on u and v
 * (rng.normal(0, pixel_noise, size=(n, 2))). */
void camera_measure(CameraModel *model, const double p[3], const double eta[3], const double (*noise)[2],
                    CameraFrame *frame);

/* camera.interaction_matrix (2.11) of point k into rows 2k, 2k+1 of L (6 columns, row-major), at depth z. */
void camera_interaction_rows(const double y[2], double z, double f, double *rows);

#endif
