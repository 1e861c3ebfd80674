/* Four threads, each on its own force-element handle, evaluate the same pseudo-random wheelset
   states as a serial pass on one handle; every result must be identical bit for bit (FASTSIM
   and the FASTSIM creep table). Built and run by tests/c_smoke.rs with the Manchester benchmark
   profiles (S1002 wheel, UIC60 rail) as arguments. */
#include "freightdyn.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#define THREADS 4
#define STATES 2000

static int failures = 0;

#define CHECK(cond)                                                  \
    do {                                                             \
        if (!(cond)) {                                               \
            printf("FAILED at line %d: %s\n", __LINE__, #cond);      \
            failures++;                                              \
        }                                                            \
    } while (0)

static FdWheelsetState states[STATES];
static FdTrackInputs inputs[STATES];
static FdWheelsetForces serial[STATES];
static FdWheelsetForces parallel[THREADS][STATES];

struct job {
    FdWheelRail *element;
    FdWheelsetForces *out;
    int status;
};

/* A deterministic generator of uniform numbers in [-1, 1). */
static unsigned long long seed = 0x9E3779B97F4A7C15ull;
static double uniform(void) {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(seed >> 11) / 4503599627370496.0 - 1.0;
}

/* The values of one result, without the structs' padding, for a bitwise comparison. */
static void flatten_detail(const FdContactDetail *d, double *v) {
    v[0] = d->lateral_position; v[1] = d->rolling_radius; v[2] = d->contact_angle;
    v[3] = d->normal_force; v[4] = d->longitudinal_creepage; v[5] = d->lateral_creepage;
    v[6] = d->spin_creepage; v[7] = d->fx; v[8] = d->fy; v[9] = d->mz; v[10] = d->a; v[11] = d->b;
    v[12] = d->lateral_force; v[13] = d->vertical_force; v[14] = d->l_over_v; v[15] = d->flange;
}

static int identical(const FdWheelsetForces *a, const FdWheelsetForces *b) {
    double u[35], w[35];
    memset(u, 0, sizeof u);
    memset(w, 0, sizeof w);
    u[0] = a->lateral_force; u[1] = a->yaw_moment; u[2] = a->torsion_moment;
    w[0] = b->lateral_force; w[1] = b->yaw_moment; w[2] = b->torsion_moment;
    flatten_detail(&a->right, u + 3); flatten_detail(&a->left, u + 19);
    flatten_detail(&b->right, w + 3); flatten_detail(&b->left, w + 19);
    return memcmp(u, w, sizeof u) == 0;
}

static void *run(void *arg) {
    struct job *j = (struct job *)arg;
    int i;
    j->status = FD_OK;
    for (i = 0; i < STATES && j->status == FD_OK; i++)
        j->status = fd_wheel_rail_forces(j->element, &states[i], 20.0, &inputs[i], &j->out[i]);
    return NULL;
}

static void one_law(const char *wheel, const char *rail, int law) {
    FdTrack track = {1.435, 0.014, 0.0, 1.360, 0.46};
    FdWheelRailOptions options;
    FdWheelRail *serial_element = NULL, *elements[THREADS];
    pthread_t threads[THREADS];
    struct job jobs[THREADS];
    int i, t, same = 1;

    track.cant = atan(1.0 / 40.0);
    CHECK(fd_wheel_rail_options_default(&options) == FD_OK);
    options.creep_law = law;
    options.table_points = 11; /* a small table: built once, shared by the handles */
    CHECK(fd_wheel_rail_new_files(wheel, wheel, rail, rail, &track, &options, &serial_element) == FD_OK);
    if (serial_element == NULL) return;
    for (i = 0; i < STATES; i++)
        CHECK(fd_wheel_rail_forces(serial_element, &states[i], 20.0, &inputs[i], &serial[i]) == FD_OK);
    for (t = 0; t < THREADS; t++) {
        elements[t] = NULL;
        CHECK(fd_wheel_rail_new_files(wheel, wheel, rail, rail, &track, &options, &elements[t]) == FD_OK);
        jobs[t].element = elements[t];
        jobs[t].out = parallel[t];
    }
    for (t = 0; t < THREADS; t++) CHECK(pthread_create(&threads[t], NULL, run, &jobs[t]) == 0);
    for (t = 0; t < THREADS; t++) {
        CHECK(pthread_join(threads[t], NULL) == 0);
        CHECK(jobs[t].status == FD_OK);
        for (i = 0; i < STATES; i++)
            if (!identical(&parallel[t][i], &serial[i])) same = 0;
    }
    CHECK(same);
    printf("law %d: %d threads x %d states identical to serial: %s\n", law, THREADS, STATES,
           same ? "yes" : "no");
    for (t = 0; t < THREADS; t++) fd_wheel_rail_free(elements[t]);
    fd_wheel_rail_free(serial_element);
}

int main(int argc, char **argv) {
    int i;
    if (argc < 3) {
        printf("usage: threads WHEEL RAIL\n");
        return 2;
    }
    for (i = 0; i < STATES; i++) {
        memset(&states[i], 0, sizeof states[i]);
        states[i].y = 6e-3 * uniform();
        states[i].yaw = 3e-3 * uniform();
        states[i].lateral_rate = 0.05 * uniform();
        states[i].yaw_rate = 0.05 * uniform();
        inputs[i].alignment = 1e-3 * uniform();
        inputs[i].alignment_rate = 0.01 * uniform();
        inputs[i].cross_level = 2e-3 * uniform();
        inputs[i].gauge_widening = 1e-3 * uniform();
    }
    one_law(argv[1], argv[2], FD_CREEP_FASTSIM);
    one_law(argv[1], argv[2], FD_CREEP_TABLE_FASTSIM);
    if (failures) {
        printf("c threads: %d checks failed\n", failures);
        return 1;
    }
    printf("c threads: all checks passed\n");
    return 0;
}
