/* libcosim (its C API, libcosimc, as shipped inside libcosimpy) in a process with no Python:
 *
 *   cosim_host FMU STEPS STEP_NS OUT_VR [VR=VALUE ...]
 *
 * Each of two rounds creates an execution with one local slave (the FMU), sets the initial values, adds a
 * last-value observer, runs STEPS steps of STEP_NS nanoseconds, prints "round R <value of OUT_VR>" (%.17g)
 * and destroys everything.  Exit status 0 only if every libcosim call succeeded.
 * The few declarations below are libcosimc's (cosim.h), written out because libcosimpy ships no header.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct cosim_execution_s cosim_execution;
typedef struct cosim_slave_s cosim_slave;
typedef struct cosim_observer_s cosim_observer;

cosim_execution *cosim_execution_create(int64_t start_time, int64_t step_size);
int cosim_execution_destroy(cosim_execution *execution);
cosim_slave *cosim_local_slave_create(const char *fmu_path, const char *instance_name);
int cosim_local_slave_destroy(cosim_slave *slave);
int cosim_execution_add_slave(cosim_execution *execution, cosim_slave *slave);
int cosim_execution_set_real_initial_value(cosim_execution *execution, int slave, uint32_t vr, double value);
cosim_observer *cosim_last_value_observer_create(void);
int cosim_observer_destroy(cosim_observer *observer);
int cosim_execution_add_observer(cosim_execution *execution, cosim_observer *observer);
int cosim_execution_step(cosim_execution *execution, int64_t steps);
int cosim_observer_slave_get_real(cosim_observer *observer, int slave, const uint32_t vr[], size_t nv, double values[]);
const char *cosim_last_error_message(void);
void cosim_log_set_output_level(int level);

#define CHECK(ok, what)                                                                    \
    do {                                                                                   \
        if (!(ok)) {                                                                       \
            fprintf(stderr, "cosim_host: %s failed: %s\n", what, cosim_last_error_message()); \
            return 1;                                                                      \
        }                                                                                  \
    } while (0)

static int run_round(int round, int argc, char **argv)
{
    int64_t steps = strtoll(argv[2], NULL, 10), step_ns = strtoll(argv[3], NULL, 10);
    uint32_t out_vr = (uint32_t)strtoul(argv[4], NULL, 10);
    cosim_execution *ex = cosim_execution_create(0, step_ns);
    CHECK(ex, "cosim_execution_create");
    cosim_slave *slave = cosim_local_slave_create(argv[1], "fmu");
    CHECK(slave, "cosim_local_slave_create");
    int index = cosim_execution_add_slave(ex, slave);
    CHECK(index >= 0, "cosim_execution_add_slave");
    for (int i = 5; i < argc; i++) {
        char *end;
        uint32_t vr = (uint32_t)strtoul(argv[i], &end, 10);
        CHECK(*end == '=', "parsing VR=VALUE");
        CHECK(cosim_execution_set_real_initial_value(ex, index, vr, strtod(end + 1, NULL)) == 0,
              "cosim_execution_set_real_initial_value");
    }
    cosim_observer *observer = cosim_last_value_observer_create();
    CHECK(observer && cosim_execution_add_observer(ex, observer) == 0, "cosim_execution_add_observer");
    CHECK(cosim_execution_step(ex, steps) == 0, "cosim_execution_step");
    double value;
    CHECK(cosim_observer_slave_get_real(observer, index, &out_vr, 1, &value) == 0, "cosim_observer_slave_get_real");
    printf("round %d %.17g\n", round, value);
    fflush(stdout);
    CHECK(cosim_execution_destroy(ex) == 0, "cosim_execution_destroy");
    CHECK(cosim_observer_destroy(observer) == 0, "cosim_observer_destroy");
    CHECK(cosim_local_slave_destroy(slave) == 0, "cosim_local_slave_destroy");
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: %s FMU STEPS STEP_NS OUT_VR [VR=VALUE ...]\n", argv[0]);
        return 2;
    }
    cosim_log_set_output_level(4); /* errors only */
    for (int round = 1; round <= 2; round++)
        if (run_round(round, argc, argv) != 0) return 1;
    return 0;
}
