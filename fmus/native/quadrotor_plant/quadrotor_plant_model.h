/* The quadrotor plant of fmus/models/quadrotor_plant.py (with rigid_body.py and rotors.py) in C: the equations
 * only, no FMI. fmi2_quadrotor_plant.c wraps it as an FMI 2 co-simulation FMU; an FMI 3 wrapper can use the same
 * functions. Every function that can refuse writes a one-line message (without the FMU's name) and returns 0. */
#ifndef QUADROTOR_PLANT_MODEL_H
#define QUADROTOR_PLANT_MODEL_H

#include <stddef.h>

#define QP_MESSAGE_SIZE 512
#define QP_MAX_MODE_LENGTH 127

typedef enum { QP_THRUST_TORQUE, QP_ROTOR_SPEEDS, QP_N_INPUT_MODES } QpInputMode;

/* The parameters of the Python FMU, in its declaration order (that order decides which bad value is reported). */
typedef struct {
    double mass, J[3], g, arm_length, rotor_inertia, thrust_coefficient, torque_ratio;
    char input_mode[QP_MAX_MODE_LENGTH + 1];
    int rotor_inertia_torques;
    double drag_coefficient, motor_time_constant, rotor_speed_min, rotor_speed_max;
    int ideal_attitude, ground_contact;
    double ground_z, ground_friction, max_substep;
    double p0[3], v0[3], eta0[3], omega0[3];
} QpParameters;

/* The inputs, held over a step. */
typedef struct {
    double T, tau[3], rotor_speed_cmd[4], eta_cmd[3], force[3], wind_velocity[3], wind_rate[3];
} QpInputs;

/* What the FMU publishes. */
typedef struct {
    double p[3], v[3], eta[3], omega[3], eta_dot[3], rotor_speed[4];
    int landed;
} QpOutputs;

/* The model built from the parameters, and its state: plain values, so a copy is an FMU state. */
typedef struct {
    /* RigidBody */
    double m, g, J[3], J_inv[3], max_substep;
    int has_ground;
    double ground_z, ground_friction;
    double x[13]; /* p 0:3, v 3:6, q 6:10 (scalar first, body to N), omega 10:13 */
    int contact;  /* touching the ground */
    /* Rotors */
    double c_f, mix[4][4], unmix[4][4], J_r, tau_m, speed_min, speed_max;
    double speeds[4], mean_speeds[4], accelerations[4];
    /* QuadrotorPlantModel */
    QpInputMode input_mode;
    int rotor_torques, ideal_attitude, uses_rotors, rotors_actuate, first_step;
    double drag;
    double rate_disturbance[3], eta_dot_ideal[3];
} QpModel;

extern const char *const QP_INPUT_MODE_NAMES[QP_N_INPUT_MODES];

/* The defaults of the Python FMU. */
void qp_default_parameters(QpParameters *p);

/* QuadrotorPlant.check_parameters and initialize: the declared bounds in declaration order, then the model's own
 * checks in the order the Python model makes them; the model built and started. 0 and `message` on refusal. */
int qp_initialize(QpModel *model, const QpParameters *p, char *message, size_t size);

/* 1 when the Python FMU warns about these parameters (tau_r without a motor model), with the warning. */
int qp_rotor_torque_warning(const QpParameters *p, char *message, size_t size);

/* QuadrotorPlantModel.step over h with the inputs held. 0 and `message` when the step cannot be taken. */
int qp_step(QpModel *model, double h, const QpInputs *in, char *message, size_t size);

/* QuadrotorPlantModel.outputs and the FMU's rotor speeds and landed flag. 0 and `message` when they cannot be
 * computed (the ideal attitude's W of (2.8) singular). */
int qp_outputs(const QpModel *model, QpOutputs *out, char *message, size_t size);

#endif
