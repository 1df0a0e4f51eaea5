/* Files as bytes (mpi_files.h). */
#include "mpi_files.h"

#include <stdio.h>
#include <stdlib.h>

char *am_mpi_slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *data = NULL;
    *len = 0;
    FILE *m = open_memstream(&data, len);
    char chunk[65536];
    size_t k;
    int bad = !m;
    while (m && (k = fread(chunk, 1, sizeof chunk, f)) > 0)
        bad |= fwrite(chunk, 1, k, m) != k;
    bad |= ferror(f);
    if (m)
        bad |= fclose(m) != 0;
    fclose(f);
    if (bad) {
        free(data);
        return NULL;
    }
    return data;
}
