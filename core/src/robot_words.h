/* The words the core's outputs use for a robot's parts (plan-file traces,
 * the terminal's plan table, report captions): the robot's own, from its
 * ABI 1.6 output fields (robot.h), else LIBRA's, the words every output used
 * before 1.6, so an older robot's outputs do not change. */
#ifndef AMPLAN_CORE_ROBOT_WORDS_H
#define AMPLAN_CORE_ROBOT_WORDS_H

#include <amplan/robot.h>

#include <stddef.h>

typedef struct am_words {
    const char *limb;     /* "leg" */
    const char *limbs;    /* "legs" */
    const char *contact;  /* "peg" */
    const char *contacts; /* "pegs" */
    const char *point[AM_LIMB_MAX_POINTS]; /* describe()'s points; NULL: write "p<k>" */
    int torques;          /* the robot reports joint torques: outputs show them */
    int own;              /* the robot named its parts (not the defaults) */
} am_words;

/* d's words, with the defaults for what d does not give. The strings are
 * d's or static; they live as long as d. */
void am_robot_words(const am_robot_def *d, am_words *out);

/* Whether d reports joint torques (not AM_ROBOT_NO_TORQUES): outputs show
 * torque columns. */
int am_robot_torques(const am_robot_def *d);

/* AM_OK if every word d gives can stand as a plan file's key: 1 to 31 of
 * [a-z0-9_], starting with a letter, and at most AM_LIMB_MAX_POINTS point
 * names. Otherwise AM_ERR_PLUGIN with why (size bytes) saying which word
 * is wrong and why. */
int am_robot_words_check(const am_robot_def *d, char *why, size_t size);

#endif
