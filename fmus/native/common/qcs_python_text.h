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

/* The shortest digits of x that read back (repr's), as a digit string and a decimal exponent: x = 0.d1d2.. * 10^e10
 * with d1 != 0 (for x != 0). */
static int py_shortest_digits(double x, char digits[32], int *e10) {
    char buffer[64];
    for (int precision = 1; precision <= 17; precision++) {
        snprintf(buffer, sizeof buffer, "%.*e", precision - 1, fabs(x));
        if (strtod(buffer, NULL) == fabs(x)) break;
    }
    int n = 0;
    const char *p = buffer;
    for (; *p && *p != 'e'; p++)
        if (*p != '.') digits[n++] = *p;
    while (n > 1 && digits[n - 1] == '0') n--;
    digits[n] = '\0';
    *e10 = atoi(p + 1) + 1;
    return n;
}

/* numpy's dragon4 of |x| with unique digits cut at 8 decimals: positional ("0.5", "12.", "0.10566434") or
 * scientific ("1.5e-05", "1.e+08"), without sign or padding. */
static void py_numpy_digits(double x, int scientific, char *out, size_t size) {
    char digits[32];
    int e10, n = py_shortest_digits(x, digits, &e10);
    if (scientific) {
        if (n - 1 > 8) { /* cut at 8 digits after the first, rounded on the exact value */
            char buffer[64];
            snprintf(buffer, sizeof buffer, "%.8e", fabs(x));
            n = 0;
            const char *p = buffer;
            for (; *p && *p != 'e'; p++)
                if (*p != '.') digits[n++] = *p;
            while (n > 1 && digits[n - 1] == '0') n--;
            digits[n] = '\0';
            e10 = atoi(p + 1) + 1;
        }
        const int exponent = x == 0.0 ? 0 : e10 - 1;
        snprintf(out, size, "%c.%se%c%02d", digits[0], digits + 1, exponent < 0 ? '-' : '+', abs(exponent));
        return;
    }
    char text[400];
    if (x == 0.0) {
        snprintf(text, sizeof text, "0.");
    } else if (n - e10 > 8) { /* more than 8 decimals: rounded to 8 on the exact value, zeros trimmed */
        snprintf(text, sizeof text, "%.8f", fabs(x));
        size_t len = strlen(text);
        while (text[len - 1] == '0') text[--len] = '\0';
    } else {
        size_t j = 0;
        if (e10 <= 0) {
            text[j++] = '0', text[j++] = '.';
            for (int i = 0; i < -e10; i++) text[j++] = '0';
            for (int i = 0; i < n; i++) text[j++] = digits[i];
        } else {
            for (int i = 0; i < e10; i++) text[j++] = i < n ? digits[i] : '0';
            text[j++] = '.';
            for (int i = e10; i < n; i++) text[j++] = digits[i];
        }
        text[j] = '\0';
    }
    snprintf(out, size, "%s", text);
}

/* A 1-D float64 numpy array of n <= 8 elements as numpy's default print options write it, its elements joined by
 * `separator`: " " for str() ("[0.5 0.6 0.7]", "[ 0.5 -1.   3.25]", "[1.e-05 5.e-01 1.e+00]", "[inf 0.9 0.9]"),
 * ", " inside repr()'s "array(...)". */
static void py_numpy_items(const double *x, int n, const char *separator, char *out, size_t size) {
    char item[8][64];
    int finite = 0, scientific = 0, negative_inf = 0;
    double largest = 0.0, smallest = INFINITY;
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i])) {
            negative_inf |= isinf(x[i]) && x[i] < 0;
            continue;
        }
        finite++;
        if (x[i] != 0.0) largest = fmax(largest, fabs(x[i])), smallest = fmin(smallest, fabs(x[i]));
    }
    if (largest > 0.0 && (largest >= 1e8 || smallest < 1e-4 || largest / smallest > 1000.0)) scientific = 1;
    int pad_left = 0, pad_right = 0, exp_digits = 0; /* pad_right: the decimals of the longest fraction */
    for (int i = 0; i < n; i++) {
        if (!isfinite(x[i])) continue;
        py_numpy_digits(x[i], scientific, item[i], sizeof item[i]);
        const char *point = strchr(item[i], '.');
        const char *end = scientific ? strchr(item[i], 'e') : item[i] + strlen(item[i]);
        const int left = (int)(point - item[i]) + (signbit(x[i]) ? 1 : 0), right = (int)(end - point - 1);
        pad_left = left > pad_left ? left : pad_left;
        pad_right = right > pad_right ? right : pad_right;
        if (scientific && (int)strlen(end + 2) > exp_digits) exp_digits = (int)strlen(end + 2);
    }
    const int width_right = scientific ? exp_digits + 2 + pad_right : pad_right; /* numpy's pad_right */
    if (finite < n) { /* room for nan and inf */
        const int offset = width_right + 1, nan_len = 3, inf_len = 3 + negative_inf;
        if (nan_len - offset > pad_left) pad_left = nan_len - offset;
        if (inf_len - offset > pad_left) pad_left = inf_len - offset;
    }
    size_t j = (size_t)snprintf(out, size, "[");
    for (int i = 0; i < n && j < size; i++) {
        char text[96];
        const char *sign = signbit(x[i]) ? "-" : "";
        if (!isfinite(x[i])) {
            snprintf(text, sizeof text, "%*s", pad_left + width_right + 1, isnan(x[i]) ? "nan" : x[i] > 0 ? "inf" : "-inf");
        } else if (scientific) { /* every mantissa with the same number of decimals, zeros added */
            const char *point = strchr(item[i], '.'), *e = strchr(item[i], 'e');
            const int left = (int)(point - item[i]) + (int)strlen(sign), decimals = (int)(e - point - 1);
            snprintf(text, sizeof text, "%*s%s%.*s%.*s%s", pad_left - left, "", sign, (int)(e - item[i]), item[i],
                     pad_right - decimals, "00000000000000000000", e);
        } else {
            const char *point = strchr(item[i], '.');
            const int left = (int)(point - item[i]) + (int)strlen(sign), right = (int)strlen(point + 1);
            snprintf(text, sizeof text, "%*s%s%s%*s", pad_left - left, "", sign, item[i], pad_right - right, "");
        }
        j += (size_t)snprintf(out + j, size - j, "%s%s", i ? separator : "", text);
    }
    if (j < size) snprintf(out + j, size - j, "]");
}

__attribute__((unused)) static void py_numpy_str(const double *x, int n, char *out, size_t size) {
    py_numpy_items(x, n, " ", out, size);
}

__attribute__((unused)) static void py_numpy_repr(const double *x, int n, char *out, size_t size) {
    char items[512];
    py_numpy_items(x, n, ", ", items, sizeof items);
    /* a message only: a repr longer than `out` is cut (the check keeps gcc's -Wformat-truncation quiet) */
    if (snprintf(out, size, "array(%s)", items) >= (int)size && size > 0) out[size - 1] = '\0';
}

#endif
