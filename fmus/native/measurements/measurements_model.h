/* The Vicon + AHRS measurement model of fmus/models/sensors.py (thesis Sections 2.2 and 3.4) in C, without FMI:
 * sample clocks, sample-and-hold, the Vicon velocity filter, AHRS noise with constant + random-walk biases, the
 * wrapped angles and the yaw rate of (2.8), drawing numpy's random numbers (qcs_numpy_random.h). The FMI 2
 * wrapper is fmi2_measurements.c; an FMI 3 wrapper would use this model as it is. */
#ifndef MEASUREMENTS_MODEL_H
#define MEASUREMENTS_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "qcs_numpy_random.h"

#define MEASUREMENTS_VICON_MAX_RATE 200.0 /* Hz, Section 2.2 ("a frequency of up to 200 Hz") */
#define MEASUREMENTS_MESSAGE 400          /* room for one timing message */

/* The parameters of MeasurementModel (the Measurements FMU's). */
typedef struct {
    double vicon_rate, position_noise[3], velocity_filter_time_constant, v0[3];
    double ahrs_rate, eta_noise[3], omega_noise[3], eta_bias[3], omega_bias[3];
    double eta_bias_random_walk[3], omega_bias_random_walk[3];
    int noise;
    int64_t seed;
} MeasurementsParameters;

typedef enum { MEASUREMENTS_VICON, MEASUREMENTS_AHRS } MeasurementsSensor;

/* sensors.SampleClock: instants t0 + k / rate, each taken at the first step boundary at or after it */
typedef struct {
    MeasurementsSensor sensor; /* its name in messages */
    double rate, t0;
    double index;     /* the last sample instant taken, k (an integer) */
    double last_time; /* the time stamp of the last sample */
    int warned;
    int step_checked; /* checked_step is a step found dividing the period */
    double checked_step;
} MeasurementsClock;

/* A built model (plain values: copying it copies the model, its random streams included). */
typedef struct {
    int noise;
    /* Vicon */
    double position_std[3], tau, v0[3];
    QcsRandom vicon_rng;
    MeasurementsClock vicon_clock;
    double p_prev[3], v[3]; /* the velocity filter: the previous sample and the estimate */
    double p_meas[3], v_meas[3];
    /* AHRS: eta channels 0..2, omega channels 3..5 */
    double noise_std[6], bias0[6], walk_std[6];
    QcsRandom ahrs_rng;
    MeasurementsClock ahrs_clock;
    double bias[6], eta_meas[3], omega_meas[3];
    double psi_dot_meas;
    int sampled_vicon, sampled_ahrs; /* whether the last step took a Vicon, an AHRS sample */
} MeasurementsModel;

/* MeasurementModel(...): 1, or 0 with the Python model's ValueError text in error. */
int measurements_build(MeasurementsModel *model, const MeasurementsParameters *parameters, char *error,
                       size_t size);

/* MeasurementModel.warnings: how many messages were written (at most max). */
int measurements_warnings(const MeasurementsModel *model, char messages[][MEASUREMENTS_MESSAGE], int max);

/* MeasurementModel.start: the first samples, at t0, of the inputs at t0. */
void measurements_start(MeasurementsModel *model, double t0, const double p[3], const double eta[3],
                        const double omega[3]);

/* MeasurementModel.step to the step boundary t (inputs at t): the timing messages to report (at most 2). */
int measurements_step(MeasurementsModel *model, double t, double step_size, const double p[3], const double eta[3],
                      const double omega[3], char messages[2][MEASUREMENTS_MESSAGE]);

/* sensors.wrap_angle: angle in (-pi, pi], unchanged (bit for bit) when already there */
double measurements_wrap_angle(double angle);

/* sensors.yaw_rate: psi_dot of eta_dot = W(eta) omega (2.8) */
double measurements_yaw_rate(const double eta[3], const double omega[3]);

/* The model part of deserialized bytes is one this code wrote. */
int measurements_valid(const MeasurementsModel *model);

#endif
