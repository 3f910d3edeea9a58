/* The outer-loop reference trajectories of fmus/models/references.py in C, without FMI: hover, line, triangle,
 * polyline and circle, with the height and yaw sinusoids and the start time. The FMI 2 wrapper is
 * fmi2_reference.c; an FMI 3 wrapper would use this model as it is. */
#ifndef REFERENCE_MODEL_H
#define REFERENCE_MODEL_H

#include <stddef.h>

#define REFERENCE_MAX_VERTICES 8
#define REFERENCE_MAX_ROUTE (2 * REFERENCE_MAX_VERTICES - 1) /* back_and_forth: v_1 .. v_n .. v_1 */

typedef enum { REFERENCE_HOVER, REFERENCE_LINE, REFERENCE_TRIANGLE, REFERENCE_POLYLINE, REFERENCE_CIRCLE,
               REFERENCE_N_TRAJECTORIES } ReferenceTrajectory;
typedef enum { REFERENCE_HOLD, REFERENCE_BACK_AND_FORTH, REFERENCE_LOOP, REFERENCE_N_REPEATS } ReferenceRepeat;

/* references.TRAJECTORIES and REPEAT_MODES, in their order (NULL-terminated) */
extern const char *const REFERENCE_TRAJECTORY_NAMES[];
extern const char *const REFERENCE_REPEAT_NAMES[];

/* The flat parameters of the Reference FMU (build_reference's arguments). */
typedef struct {
    ReferenceTrajectory trajectory;
    double point[3], end_point[3];
    double vertices[REFERENCE_MAX_VERTICES][3];
    int n_vertices;
    double speed;
    ReferenceRepeat repeat;
    double radius, center[3], phase0;
    int direction;
    double start_time;
    double height_amplitude, height_omega;
    double yaw, yaw_amplitude, yaw_omega;
} ReferenceParameters;

/* offset + amplitude sin(omega tau) */
typedef struct {
    double offset, amplitude, omega;
} ReferenceSinusoid;

/* A built trajectory (plain values: copying it copies the model). */
typedef struct {
    ReferenceTrajectory kind; /* line, triangle and polyline are all a polyline path */
    double start_time;
    ReferenceSinusoid yaw, height;
    double point[3]; /* hover */
    /* polyline path: the route's points, its edges' unit vectors and the cumulative lengths */
    ReferenceRepeat repeat;
    double speed;
    int n_route;
    double route[REFERENCE_MAX_ROUTE][3], unit[REFERENCE_MAX_ROUTE - 1][3], cum[REFERENCE_MAX_ROUTE];
    double length;
    /* circle */
    double radius, center[3], phase0, omega;
} ReferenceModel;

/* build_reference with start_time = origin: 1, or 0 with the Python model's ValueError text in error. */
int reference_build(ReferenceModel *model, const ReferenceParameters *parameters, double origin, char *error,
                    size_t size);

/* Trajectory.sample_floats at t: p, v, a (3 each) and psi, psi_dot, psi_ddot. */
void reference_sample(const ReferenceModel *model, double t, double p[3], double v[3], double a[3], double psi[3]);

/* Trajectory.constant: every sample is the same (a hover without sinusoids). */
int reference_constant(const ReferenceModel *model);

#endif
