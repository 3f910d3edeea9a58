/* The outer-loop controllers of fmus/models/outer_loop.py and saturation.py in C, without FMI: the nested
 * saturations of Chapters 3 and 5 in B and in N^psi (two levels, or three with the integrator of Remark 3.3 and
 * Section 5.4), the Corollary 3.5 tracking form, the linear law u = K x of Chapter 4, smooth (3.18) or hard
 * saturation, and the mappings (3.10) and (4.45). The FMI 2 wrapper is fmi2_outer_loop.c. */
#ifndef OUTER_LOOP_MODEL_H
#define OUTER_LOOP_MODEL_H

#include <stddef.h>

typedef enum { BODY_NESTED, BODY_NESTED_INTEGRAL, BODY_TRACKING, NPSI_NESTED, NPSI_LINEAR,
               OUTER_LOOP_N_CONTROLLERS } OuterLoopController;
typedef enum { SATURATION_SMOOTH, SATURATION_HARD, OUTER_LOOP_N_SATURATIONS } OuterLoopSaturation;

/* outer_loop.CONTROLLERS and saturation.KINDS, in their order (NULL-terminated) */
extern const char *const OUTER_LOOP_CONTROLLER_NAMES[];
extern const char *const OUTER_LOOP_SATURATION_NAMES[];

/* The OuterLoop FMU's parameters (make_controller's arguments): three levels of gains and bounds, innermost
 * first, each per axis (Remark 3.4). */
typedef struct {
    OuterLoopController controller;
    OuterLoopSaturation saturation;
    double mass, g;
    int integral;
    double k[3][3], M[3][3], L[3][3];
    double K[3][6];
} OuterLoopParameters;

typedef struct {
    double p[3], v[3], eta[3], omega[3], psi_dot, p_d[3], v_d[3], a_d[3], psi_d, u_offset[3];
} OuterLoopInputs;

/* A built controller (plain values: copying it copies the model, its integrator included). */
typedef struct {
    OuterLoopController controller;
    OuterLoopSaturation saturation;
    int levels; /* 2, 3 (with the integrator xi), 0 for npsi_linear */
    int tracking, npsi;
    double k[3][3];
    double L[3][3], M[3][3], beta[3][3]; /* per level and axis; beta = M - L */
    double mass, g;
    double xi[3];
    double K[3][6];
    double phi_m, theta_m, T_max; /* the bounds the levels imply (T_max inf for npsi_linear) */
} OuterLoopModel;

/* make_controller: 1, or 0 with the Python model's ValueError text in error. */
int outer_loop_build(OuterLoopModel *model, const OuterLoopParameters *parameters, char *error, size_t size);

/* references(x): thrust T, roll and pitch references, the virtual control u. */
void outer_loop_references(const OuterLoopModel *model, const OuterLoopInputs *x, double *thrust, double *phi,
                           double *theta, double u[3]);

/* step(h, x): the integrator over a step with the inputs held (nothing for the static laws). */
void outer_loop_step(OuterLoopModel *model, double h, const OuterLoopInputs *x);

/* The design conditions of Theorem 3.1 / Remark 3.3 that fail for the model's levels and gains, one message each
 * ("(3.8) max M_1j < sqrt(ab/2) min L_2j: 0.1 vs 0.09 -> FAILS"), as check_nested_conditions words them;
 * returns their number (none for npsi_linear). */
int outer_loop_failed_conditions(const OuterLoopModel *model, char messages[][160], int capacity);

#endif
