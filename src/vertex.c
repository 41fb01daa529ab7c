/* vertex.c: the vertex stage. Runs the program's vertex shader once per vertex (not per
 * triangle corner: indexed vertices are shaded once, as on a GPU's post-transform cache). */
#include "lumina/raster.h"

/* Only the program's varying_count varyings are written: nothing downstream reads the other
 * slots (clipping interpolates varying_count of them, the raster stage the same), so they
 * are left as they are instead of being cleared at 64 bytes a vertex. */
void lum_shade_vertices(const lum_program *p, const lum_vertex_in *in, int count,
                        lum_clip_vertex *out)
{
    if (p->vertex_batch) {
        p->vertex_batch(p->uniforms, in, count, out);
        return;
    }
    for (int i = 0; i < count; i++)
        out[i].position = p->vertex(p->uniforms, &in[i], out[i].varyings);
}
