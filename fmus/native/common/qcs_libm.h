/* The C math library of a source FMU built by a foreign importer (issue 21, "Source FMUs").
 *
 * On glibc, sin, cos, exp, nearbyint, ... live in libm.so.6, which a shared library must be linked with (-lm).
 * An FMI 2.0 source FMU cannot say so to its importer: SourceFiles names files only, and fmpy's builder (and a
 * plain `cc -shared` of the sources) do not link libm. The FMU then loads in hosts that happen to carry libm
 * (Python, C++ tools) and fails in a bare C host: "undefined symbol: nearbyint". sources/buildDescription.xml
 * declares the library (FMI 3.0's <Library name="m"/>), for the importers that read it; for the others, this
 * header makes the FMU carry its own definitions of the math functions (hidden, so the FMU's calls bind to them
 * and nothing is exported), each calling the function of that name in libm.so.6, resolved once when the FMU is
 * loaded. The same libm functions run as with -lm: the results are the same bits, and a function this list
 * lacks shows as an undefined symbol again (tests/test_source_fmus.py loads every native FMU built that way in
 * a C host without libm).
 *
 * The project's own build links libm and defines QCS_LIBM_LINKED: then this header defines nothing. On other
 * systems (macOS, Windows, musl) the math functions are in the C library itself, and nothing is needed.
 *
 * Use: expand QCS_LIBM_FUNCTIONS once per FMU (qcs_fmi2_common.h's QCS_FMI2_INSTANCE_FUNCTIONS does), and call
 * qcs_libm_ready in fmi2Instantiate (it does too).
 */
#ifndef QCS_LIBM_H
#define QCS_LIBM_H

#include <math.h>

#if defined(__linux__) && !defined(QCS_LIBM_LINKED)
#include <dlfcn.h>
#include <string.h>

/* a function pointer as the table keeps it; ISO C converts it to any other function pointer type and back */
typedef void (*qcs_libm_function)(void);

/* the double functions of C99's <math.h> that glibc keeps in libm (frexp, ldexp, modf, scalbn are in libc) */
#define QCS_LIBM_D_D(X)                                                                                          \
    X(acos) X(asin) X(atan) X(cos) X(sin) X(tan) X(acosh) X(asinh) X(atanh) X(cosh) X(sinh) X(tanh) X(exp)      \
    X(exp2) X(expm1) X(log) X(log10) X(log1p) X(log2) X(logb) X(cbrt) X(sqrt) X(erf) X(erfc) X(lgamma)          \
    X(tgamma) X(ceil) X(floor) X(nearbyint) X(rint) X(round) X(trunc) X(fabs)
#define QCS_LIBM_D_DD(X)                                                                                         \
    X(atan2) X(pow) X(hypot) X(fmod) X(remainder) X(fdim) X(fmax) X(fmin) X(nextafter) X(copysign)
#define QCS_LIBM_L_D(X) X(lround) X(lrint)
#define QCS_LIBM_LL_D(X) X(llround) X(llrint)

#define QCS_LIBM_NAME(f) #f,
static const char *const qcs_libm_names[] __attribute__((unused)) = {
    QCS_LIBM_D_D(QCS_LIBM_NAME) QCS_LIBM_D_DD(QCS_LIBM_NAME) QCS_LIBM_L_D(QCS_LIBM_NAME)
    QCS_LIBM_LL_D(QCS_LIBM_NAME) "fma", "sincos"};
#define QCS_LIBM_COUNT (sizeof qcs_libm_names / sizeof qcs_libm_names[0])

#define QCS_LIBM_SLOT(f) qcs_libm_slot_##f,
enum { QCS_LIBM_D_D(QCS_LIBM_SLOT) QCS_LIBM_D_DD(QCS_LIBM_SLOT) QCS_LIBM_L_D(QCS_LIBM_SLOT)
       QCS_LIBM_LL_D(QCS_LIBM_SLOT) qcs_libm_slot_fma, qcs_libm_slot_sincos };

#define QCS_LIBM_DEFINE_D_D(f)                                                                                   \
    __attribute__((visibility("hidden"))) double f(double x) {                                                   \
        return ((double (*)(double))qcs_libm_functions[qcs_libm_slot_##f])(x);                                   \
    }
#define QCS_LIBM_DEFINE_D_DD(f)                                                                                  \
    __attribute__((visibility("hidden"))) double f(double x, double y) {                                         \
        return ((double (*)(double, double))qcs_libm_functions[qcs_libm_slot_##f])(x, y);                        \
    }
#define QCS_LIBM_DEFINE_L_D(f)                                                                                   \
    __attribute__((visibility("hidden"))) long f(double x) {                                                     \
        return ((long (*)(double))qcs_libm_functions[qcs_libm_slot_##f])(x);                                     \
    }
#define QCS_LIBM_DEFINE_LL_D(f)                                                                                  \
    __attribute__((visibility("hidden"))) long long f(double x) {                                                \
        return ((long long (*)(double))qcs_libm_functions[qcs_libm_slot_##f])(x);                                \
    }

/* The definitions, the table they call through, and its filling when the FMU is loaded (libm.so.6, else the
 * process's global scope); the first name not found, or NULL. */
#define QCS_LIBM_FUNCTIONS                                                                                       \
    static qcs_libm_function qcs_libm_functions[QCS_LIBM_COUNT];                                                             \
    static void *qcs_libm_handle;                                                                                \
    static const char *qcs_libm_missing;                                                                         \
                                                                                                                 \
    __attribute__((constructor)) static void qcs_libm_resolve(void) {                                           \
        qcs_libm_handle = dlopen("libm.so.6", RTLD_NOW | RTLD_LOCAL);                                            \
        void *global = dlopen(NULL, RTLD_NOW);                                                                   \
        for (size_t i = 0; i < QCS_LIBM_COUNT; i++) {                                                            \
            void *f = qcs_libm_handle ? dlsym(qcs_libm_handle, qcs_libm_names[i]) : NULL;                        \
            if (!f && global) f = dlsym(global, qcs_libm_names[i]);                                              \
            memcpy(&qcs_libm_functions[i], &f, sizeof f); /* POSIX: dlsym's object pointer is the function's */ \
            if (!f && !qcs_libm_missing) qcs_libm_missing = qcs_libm_names[i];                                   \
        }                                                                                                        \
        if (global) dlclose(global);                                                                             \
    }                                                                                                            \
                                                                                                                 \
    __attribute__((destructor)) static void qcs_libm_release(void) {                                            \
        if (qcs_libm_handle) dlclose(qcs_libm_handle);                                                           \
        qcs_libm_handle = NULL;                                                                                  \
    }                                                                                                            \
                                                                                                                 \
    QCS_LIBM_D_D(QCS_LIBM_DEFINE_D_D)                                                                            \
    QCS_LIBM_D_DD(QCS_LIBM_DEFINE_D_DD)                                                                          \
    QCS_LIBM_L_D(QCS_LIBM_DEFINE_L_D)                                                                            \
    QCS_LIBM_LL_D(QCS_LIBM_DEFINE_LL_D)                                                                          \
                                                                                                                 \
    __attribute__((visibility("hidden"))) double fma(double x, double y, double z) {                             \
        return ((double (*)(double, double, double))qcs_libm_functions[qcs_libm_slot_fma])(x, y, z);            \
    }                                                                                                            \
                                                                                                                 \
    __attribute__((visibility("hidden"))) void sincos(double x, double *s, double *c) {                          \
        ((void (*)(double, double *, double *))qcs_libm_functions[qcs_libm_slot_sincos])(x, s, c);              \
    }                                                                                                            \
                                                                                                                 \
    static const char *qcs_libm_unresolved(void) { return qcs_libm_missing; }

#else
#define QCS_LIBM_FUNCTIONS                                                                                       \
    static const char *qcs_libm_unresolved(void) { return NULL; }
#endif

#endif
