/* What --list-plugins and --list-modules print. */
#ifndef AMPLAN_CORE_LISTING_H
#define AMPLAN_CORE_LISTING_H

#include <stdio.h>

#include "session.h"

/* Every plugin on the search path: kind, name, version, description, file,
 * parameters with defaults, ranges and units; refused files with the reason.
 * Returns AM_OK. */
am_status am_list_plugins(FILE *f);

/* The session's inventory: id, name, and for each removed module which
 * filter removed it and why. */
void am_list_modules(const am_session *s, FILE *f);

#endif /* AMPLAN_CORE_LISTING_H */
