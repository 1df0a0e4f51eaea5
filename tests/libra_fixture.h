/* Test support for the LIBRA tests: the "reconstruction" model
 * (robots/libra/models/reconstruction.yaml) built in code: the unit tests'
 * hand values are computed for its round numbers.
 * Header-only: the functions are static, used by each LIBRA test. */
#ifndef AMPLAN_TEST_LIBRA_FIXTURE_H
#define AMPLAN_TEST_LIBRA_FIXTURE_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "../robots/libra/libra_model.h"
#include "support/rng.h"

/* The reconstruction's numbers, built in code (test_model_file_matches checks
 * that the file says the same). */
static inline void build_model(libra_model *m)
{
    memset(m, 0, sizeof(*m));
    m->gravity = 9.81;
    m->total_weight = 40;
    m->circumradius = 0.10;
    for (int j = 0; j < LIBRA_N_JOINTS; j++) {
        m->link_length[j] = 0.16;
        m->link_mass[j] = 0.25;
        m->link_com[j] = 0.5;
        m->actuator[j] = (libra_actuator){21.18, 0.03, 200, 2.0};
    }
    m->link_radius = 0.01;
    m->peg_radius = 0.00635;
    const double dir[LIBRA_N_LEGS] = {150, 30, 270};
    const int bend[LIBRA_N_LEGS] = {-1, 1, 1};
    for (int i = 0; i < LIBRA_N_LEGS; i++) {
        libra_leg_model *g = &m->leg[i];
        g->hip_direction = dir[i] * DEG;
        g->bend = bend[i];
        g->range[LIBRA_HIP] = (libra_range){-55 * DEG, 55 * DEG};
        g->range[LIBRA_KNEE] = bend[i] > 0 ? (libra_range){10 * DEG, 120 * DEG}
                                           : (libra_range){-120 * DEG, -10 * DEG};
        g->stowed[LIBRA_HIP] = 0;
        g->stowed[LIBRA_KNEE] = bend[i] * 120 * DEG;
    }
    am_error err;
    assert_int_equal(libra_model_finish(m, &err), AM_OK);
}

#endif
