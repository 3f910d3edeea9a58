/* SignalSource's equations in C, in the floating-point order of the Python model, so that the values are the
 * Python FMU's bit for bit:
 *   y(t) = offset + amplitude * f(t - start_time), f = 0 before start_time (to a tolerance of 1e-12 max(1, |t|)),
 *   constant: f = 1 always; step: f = 1; ramp: f = tau; sine: f = sin(2 pi frequency tau + phase);
 *   square: f = +1 in the first half of each period 1/frequency, else -1.
 * Python's max and float % are reproduced (CPython's float_rem), sin is the same libm's. */
#include "signal_source_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* CPython's float % (float_rem): the result has the sign of the divisor. */
static double py_mod(double vx, double wx) {
    double mod = fmod(vx, wx);
    if (mod != 0.0) {
        if ((wx < 0) != (mod < 0)) mod += wx;
    } else {
        mod = copysign(0.0, wx);
    }
    return mod;
}

/* Python's max(a, b): the first argument unless the second is strictly greater. */
static double py_max(double a, double b) { return b > a ? b : a; }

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

/* ------------------------------------------------------------------------- Python's repr */
void py_float_repr(double x, char *out, size_t size) {
    if (isnan(x)) { snprintf(out, size, "nan"); return; }
    if (isinf(x)) { snprintf(out, size, x > 0 ? "inf" : "-inf"); return; }
    char buffer[64];
    for (int precision = 1; precision <= 17; precision++) {
        snprintf(buffer, sizeof buffer, "%.*e", precision - 1, x);
        if (strtod(buffer, NULL) == x) break;
    }
    /* buffer: [-]d[.ddd]e(+|-)XX */
    const char *p = buffer;
    int negative = *p == '-';
    if (negative) p++;
    char digits[32];
    size_t n = 0;
    for (; *p && *p != 'e'; p++)
        if (*p != '.') digits[n++] = *p;
    while (n > 1 && digits[n - 1] == '0') n--;
    digits[n] = '\0';
    int exponent = atoi(p + 1);
    char text[96];
    size_t j = 0;
    if (negative) text[j++] = '-';
    if (exponent < -4 || exponent >= 16) {
        text[j++] = digits[0];
        if (n > 1) {
            text[j++] = '.';
            for (size_t i = 1; i < n; i++) text[j++] = digits[i];
        }
        j += (size_t)snprintf(text + j, sizeof text - j, "e%c%02d", exponent < 0 ? '-' : '+', abs(exponent));
    } else if (exponent < 0) {
        text[j++] = '0';
        text[j++] = '.';
        for (int i = 0; i < -exponent - 1; i++) text[j++] = '0';
        for (size_t i = 0; i < n; i++) text[j++] = digits[i];
    } else {
        for (int i = 0; i <= exponent; i++) text[j++] = (size_t)i < n ? digits[i] : '0';
        text[j++] = '.';
        if ((size_t)exponent + 1 < n)
            for (size_t i = (size_t)exponent + 1; i < n; i++) text[j++] = digits[i];
        else
            text[j++] = '0';
    }
    text[j] = '\0';
    snprintf(out, size, "%s", text);
}

/* fmus.shell._format_value of a float: an integer value below 1e15 as an int, else repr. */
void py_format_float(double x, char *out, size_t size) {
    if (isfinite(x) && x == nearbyint(x) && fabs(x) < 1e15)
        snprintf(out, size, "%.0f", x == 0.0 ? 0.0 : x);
    else
        py_float_repr(x, out, size);
}

/* repr(str) of CPython for the printable ASCII and UTF-8 a parameter holds; other control bytes as \xNN. */
void py_str_repr(const char *s, char *out, size_t size) {
    const int quote = strchr(s, '\'') && !strchr(s, '"') ? '"' : '\'';
    size_t j = 0;
    if (size < 8) { if (size) out[0] = '\0'; return; }
    out[j++] = (char)quote;
    for (const unsigned char *p = (const unsigned char *)s; *p && j + 6 < size; p++) {
        if (*p == '\\' || *p == quote) { out[j++] = '\\'; out[j++] = (char)*p; }
        else if (*p == '\n') { out[j++] = '\\'; out[j++] = 'n'; }
        else if (*p == '\r') { out[j++] = '\\'; out[j++] = 'r'; }
        else if (*p == '\t') { out[j++] = '\\'; out[j++] = 't'; }
        else if (*p < 0x20 || *p == 0x7f) j += (size_t)snprintf(out + j, size - j, "\\x%02x", *p);
        else out[j++] = (char)*p;
    }
    out[j++] = (char)quote;
    out[j] = '\0';
}
