/* Wind's equations (fmus/models/turbulence.py: the von Karman and Dryden forming filters of Section 3.4, their
 * exact discretisation, the stationary start, the 1-cosine gust; the checks of fmus/components/wind_fmu.py),
 * without FMI: the model source that fmi2_wind.c (and any later FMI 3 wrapper) wraps. The white noise is numpy's
 * stream (qcs_numpy_random.h: default_rng(seed).standard_normal), so a seed gives the Python model's turbulence. */
#ifndef WIND_MODEL_H
#define WIND_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "qcs_numpy_random.h"

#define WIND_MAX_STATES 11 /* von Karman: u 2, v 3, w 3, p 1, q 1, r 1 (Dryden 8) */
#define WIND_NOISES 4      /* unit white noises of u, v, w, p */
#define WIND_OUTPUTS 6     /* u, v, w, p, q, r */
#define WIND_MAX_GROUP 4   /* the largest decoupled group of states: v with r, w with q */
#define WIND_MESSAGE 400   /* room for one warning */

typedef enum { WIND_VON_KARMAN, WIND_DRYDEN, WIND_DISCRETE_GUST, WIND_NONE, WIND_N_MODELS } WindKind;
typedef enum { WIND_RISE_HOLD, WIND_PULSE, WIND_N_SHAPES } WindGustShape;

/* turbulence.MODELS and GUST_SHAPES, NULL-terminated */
extern const char *const WIND_MODEL_NAMES[];
extern const char *const WIND_GUST_SHAPE_NAMES[];

/* WindModel's constructor arguments */
typedef struct {
    WindKind model;
    double W20, V, height, L[3], sigma[3], heading, mean_wind[3], span, gust_amplitude[3], gust_start,
        gust_duration;
    WindGustShape gust_shape;
    int normalize_variance;
    uint64_t seed;
} WindParameters;

typedef struct {
    WindKind kind;
    WindGustShape shape;
    double V, height;
    double axes[3][3]; /* columns e_u, e_v, e_w in N */
    double mean_wind[3], gust_amplitude[3], gust_start, gust_duration;
    /* the turbulence (von Karman or Dryden): x' = A x + B n, y = C x */
    int turbulent, n;
    double scales[6]; /* L_u, L_v, L_w, sigma_u, sigma_v, sigma_w */
    double a[WIND_MAX_STATES][WIND_MAX_STATES], b[WIND_MAX_STATES][WIND_NOISES], c[WIND_OUTPUTS][WIND_MAX_STATES];
    int n_groups, group_size[WIND_MAX_STATES], groups[WIND_MAX_STATES][WIND_MAX_GROUP];
    QcsRandom rng;
    double x[WIND_MAX_STATES];
    /* the transition of the last step size h: x <- [Ad F] [x; z], z ~ N(0, I) */
    int has_transition;
    double h, transition[WIND_MAX_STATES][2 * WIND_MAX_STATES];
    double uvw[3], rates[3];
} WindModel;

/* WindModel.__init__: 1 and the model built (the stationary initial state drawn), or 0 and why (the Python
 * model's message, without the FMU's name). */
int wind_build(WindModel *m, const WindParameters *p, char *why, size_t size);

/* WindModel.correlation_time: the longest L / V [s] (0 without turbulence) */
double wind_correlation_time(const WindModel *m);

/* WindModel.warnings(duration) (has_duration 0: duration None): how many, written to messages */
int wind_warnings(const WindModel *m, int has_duration, double duration, char messages[][WIND_MESSAGE], int max);

/* WindModel.start(t0): the outputs at the start time */
void wind_start(WindModel *m, double t0);

/* WindModel.step(t, h): advance to t + h: 1, or 0 and why (a step the discretisation cannot take) */
int wind_step(WindModel *m, double t, double h, char *why, size_t size);

/* WindModel.air_velocity: mean wind plus the gust along e_u, e_v, e_w [m/s] */
void wind_air_velocity(const WindModel *m, double out[3]);

#endif
