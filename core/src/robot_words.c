/* The words of a robot's outputs: see robot_words.h. */
#include "robot_words.h"

#include <stdio.h>
#include <string.h>

/* The 1.6 fields are there if the descriptor's size reaches past them. */
static int has_words(const am_robot_def *d)
{
    return d->header.size >= offsetof(am_robot_def, output_flags) + sizeof d->output_flags;
}

void am_robot_words(const am_robot_def *d, am_words *out)
{
    static const char *const libra_points[] = {"hip", "knee", "foot"};
    memset(out, 0, sizeof *out);
    out->limb = "leg";
    out->limbs = "legs";
    out->contact = "peg";
    out->contacts = "pegs";
    for (size_t k = 0; k < sizeof libra_points / sizeof libra_points[0]; k++)
        out->point[k] = libra_points[k];
    out->torques = 1;
    if (!d || !has_words(d))
        return;
    out->own = d->limb_name || d->contact_name || d->point_names;
    if (d->limb_name)
        out->limb = d->limb_name;
    if (d->limbs_name)
        out->limbs = d->limbs_name;
    if (d->contact_name)
        out->contact = d->contact_name;
    if (d->contacts_name)
        out->contacts = d->contacts_name;
    if (d->point_names) {
        memset(out->point, 0, sizeof out->point);
        for (size_t k = 0; k < AM_LIMB_MAX_POINTS && d->point_names[k]; k++)
            out->point[k] = d->point_names[k];
    }
    out->torques = !(d->output_flags & AM_ROBOT_NO_TORQUES);
}

int am_robot_torques(const am_robot_def *d)
{
    am_words w;
    am_robot_words(d, &w);
    return w.torques;
}

/* NULL if w is a usable key, else what is wrong with it. */
static const char *bad_word(const char *w)
{
    size_t n = strlen(w);
    if (n == 0 || n > 31)
        return "must be 1 to 31 characters";
    if (w[0] < 'a' || w[0] > 'z')
        return "must start with a lower-case letter";
    for (size_t i = 0; i < n; i++)
        if (!((w[i] >= 'a' && w[i] <= 'z') || (w[i] >= '0' && w[i] <= '9') || w[i] == '_'))
            return "may hold only a-z, 0-9 and _";
    return NULL;
}

int am_robot_words_check(const am_robot_def *d, char *why, size_t size)
{
    if (!has_words(d))
        return AM_OK;
    const char *field[4] = {"limb_name", "limbs_name", "contact_name", "contacts_name"};
    const char *word[4] = {d->limb_name, d->limbs_name, d->contact_name, d->contacts_name};
    for (int i = 0; i < 4; i++) {
        const char *bad = word[i] ? bad_word(word[i]) : NULL;
        if (bad) {
            snprintf(why, size, "%s %s (a plan file's key)", field[i], bad);
            return AM_ERR_PLUGIN;
        }
    }
    /* The list of limbs sits beside a trace entry's own keys. */
    static const char *const entry[] = {"step",  "module", "name",         "macro", "ok",
                                        "failure", "body", "peak_torque", "torque_ratio",
                                        "power", "stability", "stage", "dynamic", NULL};
    for (size_t i = 0; d->limbs_name && entry[i]; i++)
        if (strcmp(d->limbs_name, entry[i]) == 0) {
            snprintf(why, size, "limbs_name '%s' is a key of a trace entry already", entry[i]);
            return AM_ERR_PLUGIN;
        }
    /* The keys of one limb's entry in a trace must differ. */
    const char *key[AM_LIMB_MAX_POINTS + 4] = {d->limb_name ? d->limb_name : "leg",
                                               d->contact_name ? d->contact_name : "peg", "q",
                                               "torque"};
    size_t n = 4;
    for (size_t k = 0; d->point_names && d->point_names[k]; k++) {
        if (k >= AM_LIMB_MAX_POINTS) {
            snprintf(why, size, "point_names lists more than %d names", AM_LIMB_MAX_POINTS);
            return AM_ERR_PLUGIN;
        }
        const char *bad = bad_word(d->point_names[k]);
        if (bad) {
            snprintf(why, size, "point_names[%zu] %s", k, bad);
            return AM_ERR_PLUGIN;
        }
        key[n++] = d->point_names[k];
    }
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            if (strcmp(key[i], key[j]) == 0) {
                snprintf(why, size, "'%s' names two keys of a limb's entry in a plan file's trace",
                         key[i]);
                return AM_ERR_PLUGIN;
            }
    return AM_OK;
}
