/* vertex.c: the vertex stage. Runs the program's vertex shader once per vertex (not per
 * triangle corner: indexed vertices are shaded once, as on a GPU's post-transform cache). */
#include "lumina/raster.h"

#include <string.h>

void lum_shade_vertices(const lum_program *p, const lum_vertex_in *in, int count,
                        lum_clip_vertex *out)
{
    /* Unused varying slots are zeroed so clipping can interpolate all of them safely. */
    for (int i = 0; i < count; i++)
        memset(out[i].varyings, 0, sizeof out[i].varyings);
    if (p->vertex_batch) {
        p->vertex_batch(p->uniforms, in, count, out);
        return;
    }
    for (int i = 0; i < count; i++)
        out[i].position = p->vertex(p->uniforms, &in[i], out[i].varyings);
}
