/* C test of the geometry ABI: a 1:40 cone on a crowned rail built from point arrays, queried by y.
   Built and run by tests/c_geometry.rs. Exits non-zero on the first failed check. */
#include "freightdyn.h"

#include <math.h>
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

#define NW 1201
#define NR 801

int main(void) {
    static double wy[NW], wz[NW], ry[NR], rz[NR];
    const double taper = 0.025, crown = 0.3;
    for (int i = 0; i < NW; i++) {
        wy[i] = -0.06 + 1e-4 * i; /* conical tread, no flange */
        wz[i] = -taper * wy[i];
    }
    for (int i = 0; i < NR; i++) {
        ry[i] = -0.04 + 1e-4 * i; /* circular crown of radius 0.3 m */
        rz[i] = crown - sqrt(crown * crown - ry[i] * ry[i]);
    }
    FdProfilePoints wheel = {wy, wz, NW, -0.07, 0};
    FdProfilePoints rail = {ry, rz, NR, NAN, 0};
    FdTrack track = {1.435, 0.002, 0.0, 1.36, 0.46};
    FdGeometryTable *t = NULL;
    int s = fd_geometry_table_new(&wheel, &wheel, &rail, &rail, &track, -0.005, 0.005, 0.0005, &t);
    CHECK(s == FD_OK);
    CHECK(t != NULL);
    CHECK(fd_geometry_table_len(t) == 21);
    FdGeometryPoint p, m;
    CHECK(fd_geometry_table_query(t, 0.00325, &p) == FD_OK);
    CHECK(fd_geometry_table_query(t, -0.00325, &m) == FD_OK);
    /* symmetric pair: odd delta_r and roll; a cone gives delta_r ~ 2 * taper * y (within the roll
       coupling of a few per cent) */
    CHECK(fabs(p.delta_r + m.delta_r) < 1e-10);
    CHECK(fabs(p.roll + m.roll) < 1e-10);
    CHECK(fabs(p.delta_r / (2.0 * 0.00325) - taper) < 0.05 * taper);
    CHECK(p.r_right > p.r_left);
    /* errors: out of range, NULL, malformed profile naming its point */
    CHECK(fd_geometry_table_query(t, 0.01, &p) == FD_ERR_INVALID_INPUT);
    CHECK(fd_geometry_table_query(t, NAN, &p) == FD_ERR_INVALID_INPUT);
    CHECK(fd_geometry_table_query(NULL, 0.0, &p) == FD_ERR_NULL_POINTER);
    fd_geometry_table_free(t);
    /* options: the classical kinematics lowers the conicity by the roll coupling,
       lambda_exact = lambda_classical / (1 - lambda_classical * r / l) to first order (here to
       1e-3), and a bad yaw is rejected */
    FdGeometryTable *tc = NULL, *ty = NULL;
    CHECK(fd_geometry_table_new(&wheel, &wheel, &rail, &rail, &track, -0.005, 0.005, 0.0005, &t) == FD_OK);
    CHECK(fd_geometry_table_new_options(&wheel, &wheel, &rail, &rail, &track, -0.005, 0.005, 0.0005,
                                        0.0, 1, &tc) == FD_OK);
    FdGeometryPoint c0, c1, e1;
    CHECK(fd_geometry_table_query(tc, 0.0, &c0) == FD_OK);
    CHECK(fd_geometry_table_query(tc, 0.002, &c1) == FD_OK);
    CHECK(fd_geometry_table_query(t, 0.002, &e1) == FD_OK);
    double lc = c1.delta_r / (2.0 * 0.002), le = e1.delta_r / (2.0 * 0.002);
    double half = 0.5 * 1.435; /* contacts near the rail tops */
    CHECK(le > lc);
    CHECK(fabs(le / (lc / (1.0 - lc * c0.r_right / half)) - 1.0) < 1e-3);
    CHECK(fd_geometry_table_new_options(&wheel, &wheel, &rail, &rail, &track, -0.005, 0.005, 0.0005,
                                        0.01, 0, &ty) == FD_OK);
    FdGeometryPoint y1, y2;
    CHECK(fd_geometry_table_query(ty, 0.002, &y1) == FD_OK);
    CHECK(fd_geometry_table_query(ty, -0.002, &y2) == FD_OK);
    CHECK(fabs(y1.delta_r + y2.delta_r) < 1e-10);        /* still odd */
    CHECK(fabs(y1.delta_r - e1.delta_r) < 1e-3 * fabs(e1.delta_r)); /* second order in yaw */
    FdGeometryTable *tb = NULL;
    CHECK(fd_geometry_table_new_options(&wheel, &wheel, &rail, &rail, &track, -0.005, 0.005, 0.0005,
                                        0.5, 0, &tb) == FD_ERR_INVALID_INPUT);
    CHECK(tb == NULL);
    fd_geometry_table_free(t);
    fd_geometry_table_free(tc);
    fd_geometry_table_free(ty);
    double saved = wz[7];
    wz[7] = NAN;
    FdGeometryTable *bad = NULL;
    CHECK(fd_geometry_table_new(&wheel, &wheel, &rail, &rail, &track, -0.005, 0.005, 0.0005, &bad) ==
          FD_ERR_INVALID_PROFILE);
    CHECK(bad == NULL);
    char msg[256];
    fd_last_error_message(msg, sizeof msg);
    CHECK(strstr(msg, "point 8") != NULL);
    wz[7] = saved;
    fd_geometry_table_free(NULL);
    /* Steps far below the range (once an overflow to 0 rows) and out-of-range flags are refused. */
    {
        const double steps[] = {1e-30, 1e-12, 1e-300, 5e-324, 0.0, -1e-3, NAN, INFINITY};
        for (unsigned k = 0; k < sizeof steps / sizeof steps[0]; ++k) {
            FdGeometryTable *g = NULL;
            CHECK(fd_geometry_table_new(&wheel, &wheel, &rail, &rail, &track, -0.005, 0.005, steps[k], &g) ==
                  FD_ERR_INVALID_INPUT);
            CHECK(g == NULL);
        }
        FdGeometryTable *g = NULL;
        CHECK(fd_geometry_table_new_options(&wheel, &wheel, &rail, &rail, &track, -0.005, 0.005, 0.0005, 0.0, 7,
                                            &g) == FD_ERR_INVALID_INPUT);
        CHECK(g == NULL);
        FdProfilePoints odd = rail;
        odd.canted = 3;
        CHECK(fd_geometry_table_new(&wheel, &wheel, &odd, &odd, &track, -0.005, 0.005, 0.0005, &g) ==
              FD_ERR_INVALID_INPUT);
        CHECK(g == NULL);
    }
    if (failures == 0) {
        printf("c geometry: all checks passed\n");
        return 0;
    }
    return 1;
}
