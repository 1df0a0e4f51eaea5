/* Checkpoint blob buffers (ga_blob.h). */
#include "ga_blob.h"

#include <stdlib.h>
#include <string.h>

void ga_blob_put(ga_blob *b, const void *p, size_t n)
{
    if (b->failed)
        return;
    if (n > b->cap - b->size) {
        size_t cap = b->cap ? b->cap : 4096;
        while (n > cap - b->size)
            cap *= 2;
        unsigned char *grown = realloc(b->data, cap);
        if (!grown) {
            b->failed = 1;
            return;
        }
        b->data = grown;
        b->cap = cap;
    }
    memcpy(b->data + b->size, p, n);
    b->size += n;
}

void ga_cursor_get(ga_cursor *c, void *out, size_t n)
{
    if (c->failed || n > c->left) {
        c->failed = 1;
        memset(out, 0, n);
        return;
    }
    memcpy(out, c->p, n);
    c->p += n;
    c->left -= n;
}
