/* C test of the creep functions of the freightdyn C ABI: linear coefficients, allocation-free
   FASTSIM (also from two threads at once), the exact solver (also with caller-owned workspaces
   from two threads at once), the creep table and errors.
   Built and run by tests/c_creep.rs. Exits non-zero on the first failed check. */
#define _POSIX_C_SOURCE 200809L
#include "freightdyn.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

static int failures = 0;

#define CHECK(cond)                                                  \
    do {                                                             \
        if (!(cond)) {                                               \
            printf("FAILED at line %d: %s\n", __LINE__, #cond);      \
            failures++;                                              \
        }                                                            \
    } while (0)

static FdCreepPatch patch(double cx, double cy, double spin) {
    FdCreepPatch p;
    memset(&p, 0, sizeof p);
    p.a = 0.006;
    p.b = 0.006;
    p.normal_force = 1e5;
    p.friction = 0.3;
    p.shear_modulus_1 = 82e9;
    p.poisson_ratio_1 = 0.28;
    p.shear_modulus_2 = 82e9;
    p.poisson_ratio_2 = 0.28;
    p.longitudinal = cx;
    p.lateral = cy;
    p.spin = spin;
    return p;
}

static FdFastsimOptions fastsim_options(void) {
    FdFastsimOptions o;
    memset(&o, 0, sizeof o);
    o.nx = 20;
    o.ny = 20;
    o.scale = 1.0;
    return o;
}

typedef struct {
    double cx;
    double fx;
    int status;
} Job;

static void *worker(void *arg) {
    Job *job = (Job *)arg;
    FdFastsimOptions o = fastsim_options();
    int k;
    for (k = 0; k < 2000; k++) {
        FdCreepPatch p = patch(job->cx, 0.0, 0.0);
        FdCreepForces f;
        job->status |= fd_fastsim(&p, &o, &f);
        if (k == 0) job->fx = f.fx;
        else if (f.fx != job->fx) job->status |= 1000; /* every call gives the same bits */
    }
    return NULL;
}

static FdExactOptions exact_options(unsigned n) {
    FdExactOptions e;
    memset(&e, 0, sizeof e);
    e.nx = n;
    e.ny = n;
    e.tolerance = 1e-7;
    e.max_iterations = 2000;
    return e;
}

/* Each thread owns one workspace and solves a sequence of patches on two grid sizes (direct
   products on 12 x 12, FFT sweep on 20 x 20), reusing the workspace between grids. */
typedef struct {
    double cx;
    double fx[4];
    int status;
} ExactJob;

static void *exact_worker(void *arg) {
    ExactJob *job = (ExactJob *)arg;
    FdExactWorkspace *ws = NULL;
    job->status |= fd_exact_workspace_new(&ws);
    int k;
    for (k = 0; k < 4; k++) {
        FdExactOptions e = exact_options(k % 2 == 0 ? 12 : 20);
        FdCreepPatch p = patch(job->cx * (1 + k), 0.0005, 0.5);
        FdCreepForces f;
        job->status |= fd_exact_with_workspace(ws, &p, &e, &f, NULL);
        job->fx[k] = f.fx;
    }
    fd_exact_workspace_free(ws);
    return NULL;
}

int main(void) {
    /* Kalker 1990 Table E.3, a/b = 1, nu = 0.25: C11 = 4.12, C22 = 3.67, C23 = 1.47, C33 = 1.19. */
    double c[4];
    CHECK(fd_kalker_coefficients(1.0, 0.25, c) == FD_OK);
    CHECK(c[0] == 4.12 && c[1] == 3.67 && c[2] == 1.47 && c[3] == 1.19);
    FdCreepPatch p = patch(0.0, 0.0, 0.0);
    FdCreepCoefficients cc;
    CHECK(fd_creep_coefficients(&p, 0.75, &cc) == FD_OK);
    CHECK(fabs(cc.f11 - 0.75 * 82e9 * 36e-6 * cc.c11) < 1e-6 * cc.f11);

    /* FASTSIM: small creepage = linear theory; full slip = mu N; forces oppose creepage. */
    FdFastsimOptions o = fastsim_options();
    o.nx = 80;
    o.ny = 80;
    FdCreepForces f;
    p = patch(1e-7, 0.0, 0.0);
    CHECK(fd_fastsim(&p, &o, &f) == FD_OK);
    CHECK(fabs(f.fx + cc.f11 / 0.75 * 1e-7) < 2e-3 * cc.f11 / 0.75 * 1e-7);
    p = patch(0.5, 0.0, 0.0);
    CHECK(fd_fastsim(&p, &o, &f) == FD_OK);
    CHECK(fabs(f.fx + 3e4) < 1e-6);
    o.flexibility = 2; /* blended: same linear limit, same saturation */
    CHECK(fd_fastsim(&p, &o, &f) == FD_OK);
    CHECK(fabs(f.fx + 3e4) < 1e-6);
    o.flexibility = 7;
    CHECK(fd_fastsim(&p, &o, &f) == FD_ERR_INVALID_INPUT);
    o.flexibility = 0;

    /* Two threads with separate inputs get the same answer as one thread. */
    Job jobs[2] = {{0.001, 0.0, 0}, {0.002, 0.0, 0}};
    pthread_t th[2];
    int k;
    for (k = 0; k < 2; k++) CHECK(pthread_create(&th[k], NULL, worker, &jobs[k]) == 0);
    for (k = 0; k < 2; k++) CHECK(pthread_join(th[k], NULL) == 0);
    o = fastsim_options();
    for (k = 0; k < 2; k++) {
        FdCreepPatch q = patch(jobs[k].cx, 0.0, 0.0);
        CHECK(fd_fastsim(&q, &o, &f) == FD_OK);
        CHECK(jobs[k].status == FD_OK && jobs[k].fx == f.fx);
    }

    /* Exact theory on a coarse grid: bounded, opposing, with info; non-convergence reported. */
    FdExactOptions e;
    memset(&e, 0, sizeof e);
    e.nx = 16;
    e.ny = 16;
    e.tolerance = 1e-7;
    e.max_iterations = 2000;
    FdExactInfo info;
    p = patch(0.002, 0.0, 0.0);
    CHECK(fd_exact(&p, &e, &f, &info) == FD_OK);
    CHECK(f.fx < 0.0 && f.fx > -3e4 && info.adhesion_area > 0.0 && f.slip_area > 0.0);
    e.max_iterations = 1;
    CHECK(fd_exact(&p, &e, &f, NULL) == FD_ERR_CONVERGENCE);
    char msg[256];
    fd_last_error_message(msg, sizeof msg);
    CHECK(strstr(msg, "residual") != NULL);

    /* Exact theory in caller-owned workspaces, two threads at once: the same bits as fd_exact. */
    ExactJob ejobs[2] = {{0.0005, {0}, 0}, {-0.0008, {0}, 0}};
    for (k = 0; k < 2; k++) CHECK(pthread_create(&th[k], NULL, exact_worker, &ejobs[k]) == 0);
    for (k = 0; k < 2; k++) CHECK(pthread_join(th[k], NULL) == 0);
    for (k = 0; k < 2; k++) {
        int m;
        CHECK(ejobs[k].status == FD_OK);
        for (m = 0; m < 4; m++) {
            FdExactOptions e2 = exact_options(m % 2 == 0 ? 12 : 20);
            FdCreepPatch q = patch(ejobs[k].cx * (1 + m), 0.0005, 0.5);
            CHECK(fd_exact(&q, &e2, &f, NULL) == FD_OK);
            CHECK(ejobs[k].fx[m] == f.fx);
        }
    }
    /* A workspace survives an error and is reused; NULL workspace and pointers are refused. */
    FdExactWorkspace *ws = NULL;
    CHECK(fd_exact_workspace_new(&ws) == FD_OK && ws != NULL);
    e = exact_options(16);
    e.max_iterations = 1;
    p = patch(0.002, 0.0, 0.0);
    CHECK(fd_exact_with_workspace(ws, &p, &e, &f, NULL) == FD_ERR_CONVERGENCE);
    e.max_iterations = 2000;
    FdCreepForces g;
    CHECK(fd_exact_with_workspace(ws, &p, &e, &g, &info) == FD_OK);
    CHECK(fd_exact(&p, &e, &f, NULL) == FD_OK && f.fx == g.fx);
    CHECK(fd_exact_with_workspace(NULL, &p, &e, &g, NULL) == FD_ERR_NULL_POINTER);
    CHECK(fd_exact_with_workspace(ws, NULL, &e, &g, NULL) == FD_ERR_NULL_POINTER);
    CHECK(fd_exact_workspace_new(NULL) == FD_ERR_NULL_POINTER);
    fd_exact_workspace_free(ws);
    fd_exact_workspace_free(NULL);

    /* Table: build, evaluate, free. */
    double ratios[3] = {0.5, 1.0, 2.0};
    double range[3] = {1.5, 1.5, 12.0};
    FdCreepTable *table = NULL;
    CHECK(fd_creep_table_new(0.28, ratios, 3, 9, range, 10, 0, &table) == FD_OK);
    p = patch(0.001, 0.0, 0.0);
    CHECK(fd_creep_table_forces(table, &p, &f) == FD_OK);
    CHECK(f.fx < 0.0 && f.fx > -3e4);
    p.a = 0.02; /* a/b = 3.3, outside the table */
    CHECK(fd_creep_table_forces(table, &p, &f) == FD_ERR_INVALID_INPUT);
    fd_creep_table_free(table);
    fd_creep_table_free(NULL);
    CHECK(fd_creep_table_new(0.28, ratios, 3, 8, range, 10, 0, &table) == FD_ERR_INVALID_INPUT);

    /* Bad input and NULL pointers. */
    p = patch(0.001, 0.0, 0.0);
    p.normal_force = -1.0;
    CHECK(fd_fastsim(&p, &o, &f) == FD_ERR_INVALID_INPUT);
    CHECK(fd_fastsim(NULL, &o, &f) == FD_ERR_NULL_POINTER);
    CHECK(fd_kalker_coefficients(1.0, 0.25, NULL) == FD_ERR_NULL_POINTER);

    /* Two-valued integer arguments other than 0 and 1 are refused, not read as "yes". */
    p = patch(0.001, 0.0, 0.0);
    {
        const int bad_flags[] = {-1, 2, 5, 7, 1000};
        for (unsigned k = 0; k < sizeof bad_flags / sizeof bad_flags[0]; ++k) {
            FdFastsimOptions ob = fastsim_options();
            ob.parabolic = bad_flags[k];
            CHECK(fd_fastsim(&p, &ob, &f) == FD_ERR_INVALID_INPUT);
            FdExactOptions eb = exact_options(12);
            eb.hertz_pressure = bad_flags[k];
            CHECK(fd_exact(&p, &eb, &f, NULL) == FD_ERR_INVALID_INPUT);
            FdCreepTable *tb = NULL;
            CHECK(fd_creep_table_new(0.28, ratios, 3, 9, range, 10, bad_flags[k], &tb) == FD_ERR_INVALID_INPUT);
            CHECK(tb == NULL);
        }
        char msg[256];
        fd_last_error_message(msg, sizeof msg);
        CHECK(strstr(msg, "exact_theory = 1000") != NULL);
    }
    /* A FASTSIM window far beyond the patch is refused instead of giving nonsense. */
    {
        const double bad_windows[] = {0.5, 4.5, 100.0, 1e300, NAN};
        for (unsigned k = 0; k < sizeof bad_windows / sizeof bad_windows[0]; ++k) {
            FdFastsimOptions ow = fastsim_options();
            ow.window = bad_windows[k];
            CHECK(fd_fastsim(&p, &ow, &f) == FD_ERR_INVALID_INPUT);
        }
    }

    if (failures == 0) {
        printf("c creep: all checks passed\n");
        return 0;
    }
    printf("c creep: %d checks failed\n", failures);
    return 1;
}
