/* Python's text and arithmetic where a native twin must give the same bits or the same message as its Python
 * model: CPython's repr of floats and strings, fmus.shell's value format, Python's float %, min and max. No FMI:
 * the model sources of the twins include it too. */
#ifndef QCS_PYTHON_TEXT_H
#define QCS_PYTHON_TEXT_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* repr(float) of CPython: the shortest digits that read back, fixed notation for exponents -4..15. */
__attribute__((unused)) static void py_float_repr(double x, char *out, size_t size) {
    if (isnan(x)) { snprintf(out, size, "nan"); return; }
    if (isinf(x)) { snprintf(out, size, x > 0 ? "inf" : "-inf"); return; }
    char buffer[64];
    for (int precision = 1; precision <= 17; precision++) {
        snprintf(buffer, sizeof buffer, "%.*e", precision - 1, x);
        if (strtod(buffer, NULL) == x) break;
    }
    const char *p = buffer; /* [-]d[.ddd]e(+|-)XX */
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
__attribute__((unused)) static void py_format_value(double x, char *out, size_t size) {
    if (isfinite(x) && x == nearbyint(x) && fabs(x) < 1e15)
        snprintf(out, size, "%.0f", x == 0.0 ? 0.0 : x);
    else
        py_float_repr(x, out, size);
}

/* repr(str) of CPython for the printable ASCII and UTF-8 a parameter holds; other control bytes as \xNN. */
__attribute__((unused)) static void py_str_repr(const char *s, char *out, size_t size) {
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

/* Python's max(a, b) and min(a, b): the first argument unless the second is strictly greater / smaller. */
__attribute__((unused)) static inline double py_max(double a, double b) { return b > a ? b : a; }
__attribute__((unused)) static inline double py_min(double a, double b) { return b < a ? b : a; }

/* CPython's float % (float_rem): the result has the sign of the divisor. */
__attribute__((unused)) static inline double py_mod(double vx, double wx) {
    double mod = fmod(vx, wx);
    if (mod != 0.0) {
        if ((wx < 0) != (mod < 0)) mod += wx;
    } else {
        mod = copysign(0.0, wx);
    }
    return mod;
}

#endif
