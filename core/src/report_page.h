/* The report page's fixed parts: the head with its style sheet and the error
 * catcher, and the tail with the animation script. */
#ifndef AMPLAN_CORE_REPORT_PAGE_H
#define AMPLAN_CORE_REPORT_PAGE_H

#include <stdio.h>

/* From <!DOCTYPE html> to <body>; title is escaped. */
void am_page_head(FILE *f, const char *title);

/* The animation script and </body></html>. A page without the JSON block
 * #frames (a robot that cannot draw) has no animation; else it must hold #scene's
 * <g id="robot">, #step (range), #stepno, #info, #play, #errors and the
 * JSON block #frames ({"frames": [markup per state], "info": [text per
 * state]}). The script reads #step=N from the URL fragment, writes any
 * script error or console.error into #errors, and sets data-ready="1" on
 * <body> once it has run. */
void am_page_tail(FILE *f);

#endif /* AMPLAN_CORE_REPORT_PAGE_H */
