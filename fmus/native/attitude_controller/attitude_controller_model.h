/* AttitudePid (fmus/models/attitude_pid.py, the checks of fmus/components/attitude_controller_fmu.py) in C: the
 * equations only, no FMI. fmi2_attitude_controller.c wraps it as an FMI 2 co-simulation FMU; an FMI 3 wrapper
 * can use the same functions. */
#ifndef ATTITUDE_CONTROLLER_MODEL_H
#define ATTITUDE_CONTROLLER_MODEL_H

typedef enum { ATTITUDE_VIRTUAL_CONTROL, ATTITUDE_SIMPLIFIED, ATTITUDE_PD_FEEDFORWARD, ATTITUDE_N_MODES } AttitudeMode;
/* fmus.models.attitude_pid.TORQUE_MODES, in its order (the refusal lists them so), NULL-terminated */
extern const char *const ATTITUDE_MODE_NAMES[ATTITUDE_N_MODES + 1];

/* The inputs, held over a step. */
typedef struct {
    double eta[3], omega[3], eta_d[3], eta_d_dot[3], eta_d_ddot[3];
} AttitudeInputs;

/* The model built from the parameters, and its state: plain values, so a copy is an FMU state. */
typedef struct {
    AttitudeMode mode;
    double J[3], kp[3], ki[3], kd[3];
    double integral_limit[3], torque_limit[3]; /* a parameter 0 is none: inf */
    double integral[3];
    double saturated[3]; /* sign of the torque limit hit at the last evaluation */
} AttitudeModel;

/* AttitudePid.__init__ from checked parameters (J > 0, the gains and limits >= 0): the integral at 0. */
void attitude_build(AttitudeModel *m, AttitudeMode mode, const double J[3], const double kp[3], const double ki[3],
                    const double kd[3], const double integral_limit[3], const double torque_limit[3]);

/* AttitudePid.torque: tau from the inputs and the integral; records which limits were hit. */
void attitude_torque(AttitudeModel *m, const AttitudeInputs *x, double tau[3]);

/* AttitudePid.advance: integrate e_eta over a held step of h (conditional integration as anti-windup). */
void attitude_advance(AttitudeModel *m, double h, const AttitudeInputs *x);

#endif
