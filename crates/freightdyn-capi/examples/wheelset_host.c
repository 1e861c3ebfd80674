/* A "foreign simulator" using freightdyn's wheel/rail force element: one wheelset on tangent
   track, held by a lateral and a yaw spring to a frame that moves at constant speed, integrated
   with the classical fixed-step Runge-Kutta scheme (RK4). The state is (y [m], yaw [rad],
   dy/dt [m/s], dyaw/dt [rad/s]); the wheel/rail forces come from fd_wheel_rail_forces at every
   stage.

   Usage: wheelset_host WHEEL_PROFILE RAIL_PROFILE [CREEP_LAW [STEPS [DT]]]
     profiles: files as fd_wheel_rail_new_files reads them (e.g. the Manchester benchmark's
     S1002 .prw and UIC60 .prr); CREEP_LAW: an FD_CREEP_* number (default 2, FASTSIM);
     STEPS (default 500) of DT seconds (default 1e-3).
   Prints one line per step: t y yaw dy/dt dyaw/dt (SI, %.17g), then "host: done".
   The parameters are printed as "# name value" lines so that another program can repeat the run.

   Compile: cc -std=c99 wheelset_host.c $(pkg-config --cflags --libs freightdyn) -o wheelset_host */
#include "freightdyn.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Wheelset and suspension (a freight-car wheelset on stiff primary springs). */
static const double MASS = 1250.0;          /* wheelset mass [kg] */
static const double YAW_INERTIA = 700.0;    /* yaw moment of inertia [kg m^2] */
static const double K_LATERAL = 2.0e6;      /* lateral spring to the frame [N/m] */
static const double K_YAW = 4.0e6;          /* yaw spring to the frame [N m/rad] */
static const double SPEED = 20.0;           /* forward speed [m/s] */
static const double Y0 = 3.0e-3;            /* initial lateral displacement [m] */

static void fail(const char *what, int status) {
    char message[512];
    fd_last_error_message(message, sizeof message);
    fprintf(stderr, "wheelset_host: %s failed: %s: %s\n", what, fd_status_name(status), message);
    exit(1);
}

/* Derivative of the state x at time t. */
static void derivative(const FdWheelRail *element, const double x[4], double dx[4]) {
    FdWheelsetState s = {0};
    FdWheelsetForces f;
    int status;
    s.y = x[0];
    s.yaw = x[1];
    s.lateral_rate = x[2];
    s.yaw_rate = x[3];
    status = fd_wheel_rail_forces(element, &s, SPEED, NULL, &f);
    if (status != FD_OK) fail("fd_wheel_rail_forces", status);
    dx[0] = x[2];
    dx[1] = x[3];
    dx[2] = (f.lateral_force - K_LATERAL * x[0]) / MASS;
    dx[3] = (f.yaw_moment - K_YAW * x[1]) / YAW_INERTIA;
}

int main(int argc, char **argv) {
    FdTrack track;
    FdWheelRailOptions options;
    FdWheelRail *element = NULL;
    FdWheelRailInfo info;
    double x[4] = {0.0, 0.0, 0.0, 0.0}, k1[4], k2[4], k3[4], k4[4], tmp[4];
    double dt = 1e-3;
    long steps = 500, n;
    int status, i;

    if (argc < 3) {
        fprintf(stderr, "usage: wheelset_host WHEEL_PROFILE RAIL_PROFILE [CREEP_LAW [STEPS [DT]]]\n");
        return 2;
    }
    if (fd_abi_version() != FD_ABI_VERSION) {
        fprintf(stderr, "wheelset_host: library ABI %u, header %u\n", fd_abi_version(), FD_ABI_VERSION);
        return 1;
    }
    track.gauge = 1.435;
    track.gauge_height = 0.014;
    track.cant = atan(1.0 / 40.0);
    track.flange_back_distance = 1.360;
    track.nominal_radius = 0.46;
    status = fd_wheel_rail_options_default(&options);
    if (status != FD_OK) fail("fd_wheel_rail_options_default", status);
    if (argc > 3) options.creep_law = atoi(argv[3]);
    if (argc > 4) steps = atol(argv[4]);
    if (argc > 5) dt = atof(argv[5]);
    status = fd_wheel_rail_new_files(argv[1], argv[1], argv[2], argv[2], &track, &options, &element);
    if (status != FD_OK) fail("fd_wheel_rail_new_files", status);
    status = fd_wheel_rail_info(element, &info);
    if (status != FD_OK) fail("fd_wheel_rail_info", status);

    printf("# mass %.17g\n# yaw_inertia %.17g\n# k_lateral %.17g\n# k_yaw %.17g\n", MASS, YAW_INERTIA,
           K_LATERAL, K_YAW);
    printf("# speed %.17g\n# y0 %.17g\n# dt %.17g\n# steps %ld\n# creep_law %d\n", SPEED, Y0, dt, steps,
           options.creep_law);
    printf("# rolling_radius %.17g\n# contact_half_spacing %.17g\n", info.rolling_radius,
           info.contact_half_spacing);
    printf("# axle_load %.17g\n# friction %.17g\n# y_min %.17g\n# y_max %.17g\n# y_step %.17g\n",
           options.axle_load, options.friction, options.y_min, options.y_max, options.y_step);

    x[0] = Y0;
    printf("%.17g %.17g %.17g %.17g %.17g\n", 0.0, x[0], x[1], x[2], x[3]);
    for (n = 1; n <= steps; n++) {
        derivative(element, x, k1);
        for (i = 0; i < 4; i++) tmp[i] = x[i] + 0.5 * dt * k1[i];
        derivative(element, tmp, k2);
        for (i = 0; i < 4; i++) tmp[i] = x[i] + 0.5 * dt * k2[i];
        derivative(element, tmp, k3);
        for (i = 0; i < 4; i++) tmp[i] = x[i] + dt * k3[i];
        derivative(element, tmp, k4);
        for (i = 0; i < 4; i++) x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        printf("%.17g %.17g %.17g %.17g %.17g\n", n * dt, x[0], x[1], x[2], x[3]);
    }
    fd_wheel_rail_free(element);
    printf("host: done\n");
    return 0;
}
