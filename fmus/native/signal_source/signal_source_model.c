/* SignalSource's equations in C, in the floating-point order of the Python model, so that the values are the
 * Python FMU's bit for bit:
 *   y(t) = offset + amplitude * f(t - start_time), f = 0 before start_time (to a tolerance of 1e-12 max(1, |t|)),
 *   constant: f = 1 always; step: f = 1; ramp: f = tau; sine: f = sin(2 pi frequency tau + phase);
 *   square: f = +1 in the first half of each period 1/frequency, else -1.
 * Python's max and float % are CPython's (qcs_python_text.h), sin is the same libm's. */
#include "signal_source_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qcs_python_text.h" /* CPython's float %, max and repr */

const char *const SHAPE_NAMES[N_SHAPES] = {"constant", "step", "ramp", "sine", "square"};

int signal_source_init(SignalSourceModel *m, Shape shape, double amplitude, double offset, double start_time,
                       double frequency, double phase, char *why, size_t size) {
    if ((shape == SHAPE_SINE || shape == SHAPE_SQUARE) && frequency <= 0.0) {
        char value[40];
        py_float_repr(frequency, value, sizeof value);
        snprintf(why, size, "frequency must be positive for shape '%s', got %s", SHAPE_NAMES[shape], value);
        return 0;
    }
    *m = (SignalSourceModel){shape, amplitude, offset, start_time, frequency, phase};
    return 1;
}

double signal_source_value(const SignalSourceModel *m, double t) {
    if (m->shape == SHAPE_CONSTANT) return m->offset + m->amplitude;
    /* A tiny tolerance keeps a step placed on a grid point from flipping with rounding of k*h. */
    double tau = t - m->start_time;
    if (tau < -1e-12 * py_max(1.0, fabs(t))) return m->offset;
    tau = py_max(tau, 0.0);
    double f;
    if (m->shape == SHAPE_STEP)
        f = 1.0;
    else if (m->shape == SHAPE_RAMP)
        f = tau;
    else if (m->shape == SHAPE_SINE)
        f = sin(2.0 * M_PI * m->frequency * tau + m->phase);
    else
        f = py_mod(tau * m->frequency, 1.0) < 0.5 ? 1.0 : -1.0;
    return m->offset + m->amplitude * f;
}
