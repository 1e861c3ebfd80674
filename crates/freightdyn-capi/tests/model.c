/* C test of the compiled-model handle: a model from TOML, parameters by name, eigenvalues against
   the closed form of a damped oscillator, and the critical speed of a restrained wheelset checked
   against the sign change of its eigenvalues. Built and run by tests/c_smoke.rs. */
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

static const char *OSCILLATOR =
    "name = \"oscillator\"\n"
    "[[bodies]]\nname = \"mass\"\ndofs = [{ kind = \"lateral\", inertia = 2.0 }]\n"
    "[[elements]]\ntype = \"spring\"\nname = \"k\"\ndeflection = { \"mass.lateral\" = 1.0 }\n"
    "stiffness = 800.0\n"
    "[[elements]]\ntype = \"damper\"\nname = \"c\"\ndeflection = { \"mass.lateral\" = 1.0 }\n"
    "damping = 4.0\n";

static const char *WHEELSET =
    "name = \"restrained wheelset\"\n"
    "[[bodies]]\nname = \"ws\"\n"
    "dofs = [{ kind = \"lateral\", inertia = 1250.0 }, { kind = \"yaw\", inertia = 700.0 }]\n"
    "[[elements]]\ntype = \"spring\"\nname = \"ky\"\ndeflection = { \"ws.lateral\" = 1.0 }\n"
    "stiffness = 1.0e6\n"
    "[[elements]]\ntype = \"spring\"\nname = \"kpsi\"\ndeflection = { \"ws.yaw\" = 1.0 }\n"
    "stiffness = 1.0e6\n"
    "[[elements]]\ntype = \"wheel_rail\"\nname = \"contact\"\nlateral = { \"ws.lateral\" = 1.0 }\n"
    "yaw = { \"ws.yaw\" = 1.0 }\ncreep = { f11 = 1.0e7, f22 = 1.0e7 }\nconicity = 0.05\n"
    "rolling_radius = 0.457\ncontact_half_spacing = 0.75\n";

/* Largest real part of the model's eigenvalues at a speed [1/s]. */
static double rightmost(const FdModel *m, double speed) {
    double re[8], im[8], best = -HUGE_VAL;
    int i;
    if (fd_model_eigenvalues(m, speed, NULL, re, im, 8) != FD_OK) return NAN;
    for (i = 0; i < 4; i++)
        if (re[i] > best) best = re[i];
    return best;
}

int main(void) {
    FdModel *m = NULL;
    size_t n = 0;
    double re[2], im[2], mass[1], damping[1], stiffness[1];
    double speed = 0.0, frequency = 0.0;
    int found = -1, i;
    char message[256];

    CHECK(fd_model_new_toml(OSCILLATOR, strlen(OSCILLATOR), &m) == FD_OK);
    CHECK(fd_model_dof_count(m, &n) == FD_OK && n == 1);
    /* m = 2, c = 4, k = 800: λ = −c/(2m) ± i·√(k/m − (c/2m)²) = −1 ± i·√399. */
    CHECK(fd_model_eigenvalues(m, 10.0, NULL, re, im, 2) == FD_OK);
    for (i = 0; i < 2; i++) {
        CHECK(fabs(re[i] + 1.0) < 1e-12);
        CHECK(fabs(fabs(im[i]) - sqrt(399.0)) < 1e-12);
    }
    /* Doubling the stiffness by name: √(1600/2 − 1) = √799. */
    CHECK(fd_model_set_parameter(m, "k.stiffness", strlen("k.stiffness"), 1600.0) == FD_OK);
    CHECK(fd_model_eigenvalues(m, 10.0, NULL, re, im, 2) == FD_OK);
    CHECK(fabs(fabs(im[0]) - sqrt(799.0)) < 1e-12);
    CHECK(fd_model_matrices(m, 10.0, NULL, mass, damping, stiffness, 1) == FD_OK);
    CHECK(mass[0] == 2.0 && damping[0] == 4.0 && stiffness[0] == 1600.0);
    /* Bad input: unknown parameter (model unchanged), short buffer, NULL pointers, bad TOML. */
    CHECK(fd_model_set_parameter(m, "q.stiffness", strlen("q.stiffness"), 1.0) == FD_ERR_INVALID_MODEL);
    CHECK(fd_last_error_message(message, sizeof message) > 0 && strstr(message, "q.stiffness") != NULL);
    CHECK(fd_model_eigenvalues(m, 10.0, NULL, re, im, 1) == FD_ERR_INVALID_INPUT);
    CHECK(fd_model_eigenvalues(NULL, 10.0, NULL, re, im, 2) == FD_ERR_NULL_POINTER);
    CHECK(fd_model_eigenvalues(m, -1.0, NULL, re, im, 2) == FD_ERR_INVALID_INPUT);
    {
        FdLinearization bad = {7, 1e-3, 10.0};
        CHECK(fd_model_eigenvalues(m, 10.0, &bad, re, im, 2) == FD_ERR_INVALID_INPUT);
    }
    CHECK(fd_model_dof_count(m, &n) == FD_OK && n == 1);
    fd_model_free(m);
    m = NULL;
    CHECK(fd_model_new_toml("name = 1", 8, &m) == FD_ERR_INVALID_MODEL && m == NULL);
    fd_model_free(NULL);

    /* The restrained wheelset hunts above a critical speed: the rightmost real part changes sign
       across the reported speed. */
    CHECK(fd_model_new_toml(WHEELSET, strlen(WHEELSET), &m) == FD_OK);
    CHECK(fd_model_critical_speed(m, NULL, 1.0, 200.0, 1.0, 1e-3, &found, &speed, &frequency) == FD_OK);
    CHECK(found == 1);
    CHECK(rightmost(m, speed - 0.01) < 0.0 && rightmost(m, speed + 0.01) > 0.0);
    CHECK(frequency > 0.0);
    /* Stiffer yaw restraint raises it. */
    {
        double stiffer = 0.0;
        CHECK(fd_model_set_parameter(m, "kpsi.stiffness", strlen("kpsi.stiffness"), 4.0e6) == FD_OK);
        CHECK(fd_model_critical_speed(m, NULL, 1.0, 400.0, 1.0, 1e-3, &found, &stiffer, NULL) == FD_OK);
        CHECK(found == 1 && stiffer > speed);
    }
    fd_model_free(m);

    if (failures) {
        printf("c model: %d checks failed\n", failures);
        return 1;
    }
    printf("c model: all checks passed\n");
    return 0;
}
