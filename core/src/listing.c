/* --list-plugins and --list-modules. */
#include "listing.h"

#include <stdlib.h>
#include <string.h>

#include "tree.h"

static const char *param_type(am_param_type t)
{
    switch (t) {
    case AM_PARAM_BOOL: return "bool";
    case AM_PARAM_INT: return "int";
    case AM_PARAM_REAL: return "real";
    case AM_PARAM_STRING: return "string";
    }
    return "?";
}

static void print_plugin(void *vf, const char *path, am_plugin *p, const am_error *refusal)
{
    FILE *f = vf;
    if (!p) {
        char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
        fprintf(f, "refused  %s\n", am_error_format(refusal, line, sizeof line));
        return;
    }
    const am_plugin_header *h = p->header;
    fprintf(f, "%-8s %s %s: %s\n         file: %s\n", am_kind_name(h->kind), h->name,
            h->version ? h->version : "?", h->description ? h->description : "", path);
    for (uint32_t i = 0; i < h->n_params; i++) {
        const am_param_spec *s = &h->params[i];
        const char *unit = s->unit && *s->unit ? s->unit : "";
        if (s->type == AM_PARAM_STRING) {
            fprintf(f, "         --param %s.%s (string, default \"%s\")", h->name, s->name,
                    s->def_str);
        } else {
            char def[32], lo[32], hi[32];
            fprintf(f, "         --param %s.%s (%s, default %s%s%s, range [%s, %s])", h->name,
                    s->name, param_type(s->type), am_param_number(s, s->def, def, sizeof def),
                    *unit ? " " : "", unit, am_param_number(s, s->min, lo, sizeof lo),
                    am_param_number(s, s->max, hi, sizeof hi));
        }
        fprintf(f, "%s%s\n", s->help ? ": " : "", s->help ? s->help : "");
    }
}

am_status am_list_plugins(FILE *f)
{
    am_loader *l;
    am_error err;
    am_status st = am_loader_new(getenv("AMPLAN_PLUGIN_PATH"), &l, &err);
    if (st != AM_OK)
        return st;
    fprintf(f, "search path:");
    for (const char *const *d = am_loader_dirs(l); *d; d++)
        fprintf(f, " %s", *d);
    fprintf(f, "\n");
    am_loader_scan(l, print_plugin, f);
    am_loader_free(l);
    return AM_OK;
}

void am_list_modules(const am_session *s, FILE *f)
{
    size_t kept = 0;
    for (size_t m = 0; m < s->n_modules; m++)
        kept += s->keep[m];
    fprintf(f, "task %s, robot %s: %zu modules, %zu after the task's filters\n", s->task->name,
            s->robot_def->header.name, s->n_modules, kept);
    for (size_t m = 0; m < s->n_modules; m++) {
        if (s->keep[m])
            fprintf(f, "  %-6s %s\n", s->modules[m].id, s->modules[m].name);
        else
            fprintf(f, "  %-6s %-32s removed by filter '%s': %s\n", s->modules[m].id,
                    s->modules[m].name, s->removed_by[m] ? s->removed_by[m] : "?", s->why[m]);
    }
}
