/* vertex.c: the vertex stage. Runs the program's vertex shader once per vertex (not per
 * triangle corner: indexed vertices are shaded once, as on a GPU's post-transform cache). */
#include "lumina/raster.h"

#include <string.h>

void lum_shade_vertices(const lum_program *p, const lum_vertex_in *in, int count,
                        lum_clip_vertex *out)
{
    for (int i = 0; i < count; i++) {
        /* Unused varying slots are zeroed so clipping can interpolate all of them safely. */
        memset(out[i].varyings, 0, sizeof out[i].varyings);
        out[i].position = p->vertex(p->uniforms, &in[i], out[i].varyings);
    }
}
