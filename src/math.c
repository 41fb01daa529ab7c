/* math.c: vectors and 4x4 matrices (column-major, column vectors, as OpenGL). */
#include "lumina/math.h"

static const float DEG_TO_RAD = 3.14159265358979323846f / 180.0f;

float lum_vec3_length(lum_vec3 v)
{
    float s = lum_vec3_max_abs(v);
    if (lum_vec3_plain_length_is_safe(s))
        return sqrtf(lum_vec3_dot(v, v));
    /* |v| = s * |v / s| with s the largest magnitude: v / s has components in [-1, 1],
     * so squaring neither underflows (v ~ 1e-40) nor overflows (v ~ 1e30). Dividing, not
     * multiplying by 1 / s, which overflows for a denormal s. */
    if (!(s > 0.0f) || !isfinite(s))
        return s > 0.0f ? s : 0.0f;
    lum_vec3 u = {v.x / s, v.y / s, v.z / s};
    return s * sqrtf(lum_vec3_dot(u, u));
}

lum_vec3 lum_vec3_normalize(lum_vec3 v)
{
    float s = lum_vec3_max_abs(v);
    if (lum_vec3_plain_length_is_safe(s) && lum_vec3_is_finite(v))
        return lum_vec3_scale(v, 1.0f / sqrtf(lum_vec3_dot(v, v)));
    if (!(s > 0.0f) || !isfinite(s) || !lum_vec3_is_finite(v))
        return (lum_vec3){0.0f, 0.0f, 0.0f};
    /* Divide by s (not multiply by 1/s, which overflows for denormal s). */
    lum_vec3 u = {v.x / s, v.y / s, v.z / s};
    float inv_len = 1.0f / sqrtf(lum_vec3_dot(u, u));
    return lum_vec3_scale(u, inv_len);
}

lum_mat4 lum_mat4_identity(void)
{
    lum_mat4 r = {{0}};
    r.m[0] = r.m[5] = r.m[10] = r.m[15] = 1.0f;
    return r;
}

lum_mat4 lum_mat4_mul(const lum_mat4 *a, const lum_mat4 *b)
{
    lum_mat4 r;
    for (int col = 0; col < 4; col++)
        for (int row = 0; row < 4; row++) {
            float s = 0.0f;
            for (int k = 0; k < 4; k++)
                s += a->m[k * 4 + row] * b->m[col * 4 + k];
            r.m[col * 4 + row] = s;
        }
    return r;
}

lum_vec4 lum_mat4_mul_vec4(const lum_mat4 *m, lum_vec4 v)
{
    const float *a = m->m;
    return (lum_vec4){
        a[0] * v.x + a[4] * v.y + a[8] * v.z + a[12] * v.w,
        a[1] * v.x + a[5] * v.y + a[9] * v.z + a[13] * v.w,
        a[2] * v.x + a[6] * v.y + a[10] * v.z + a[14] * v.w,
        a[3] * v.x + a[7] * v.y + a[11] * v.z + a[15] * v.w,
    };
}

lum_vec3 lum_mat4_mul_point(const lum_mat4 *m, lum_vec3 p)
{
    return lum_vec4_xyz(lum_mat4_mul_vec4(m, (lum_vec4){p.x, p.y, p.z, 1.0f}));
}

lum_vec3 lum_mat4_mul_direction(const lum_mat4 *m, lum_vec3 d)
{
    return lum_vec4_xyz(lum_mat4_mul_vec4(m, (lum_vec4){d.x, d.y, d.z, 0.0f}));
}

lum_mat4 lum_mat4_translate(lum_vec3 t)
{
    lum_mat4 r = lum_mat4_identity();
    r.m[12] = t.x;
    r.m[13] = t.y;
    r.m[14] = t.z;
    return r;
}

lum_mat4 lum_mat4_scale(lum_vec3 s)
{
    lum_mat4 r = lum_mat4_identity();
    r.m[0] = s.x;
    r.m[5] = s.y;
    r.m[10] = s.z;
    return r;
}

lum_mat4 lum_mat4_rotate(float angle_deg, lum_vec3 axis)
{
    lum_vec3 a = lum_vec3_normalize(axis);
    if (a.x == 0.0f && a.y == 0.0f && a.z == 0.0f)
        return lum_mat4_identity();
    /* glRotate's matrix: R = a a^T (1 - c) + c I + s [a]x */
    float rad = angle_deg * DEG_TO_RAD;
    float c = cosf(rad), s = sinf(rad), t = 1.0f - c;
    lum_mat4 r = lum_mat4_identity();
    r.m[0] = a.x * a.x * t + c;
    r.m[1] = a.y * a.x * t + a.z * s;
    r.m[2] = a.z * a.x * t - a.y * s;
    r.m[4] = a.x * a.y * t - a.z * s;
    r.m[5] = a.y * a.y * t + c;
    r.m[6] = a.z * a.y * t + a.x * s;
    r.m[8] = a.x * a.z * t + a.y * s;
    r.m[9] = a.y * a.z * t - a.x * s;
    r.m[10] = a.z * a.z * t + c;
    return r;
}

lum_mat4 lum_mat4_look_at(lum_vec3 eye, lum_vec3 target, lum_vec3 up)
{
    /* gluLookAt: f = normalize(target - eye), s = normalize(f x up), u = s x f;
     * rows s, u, -f, then translate by -eye. */
    lum_vec3 f = lum_vec3_normalize(lum_vec3_sub(target, eye));
    lum_vec3 s = lum_vec3_normalize(lum_vec3_cross(f, up));
    lum_vec3 u = lum_vec3_cross(s, f);
    lum_mat4 r = lum_mat4_identity();
    r.m[0] = s.x;
    r.m[4] = s.y;
    r.m[8] = s.z;
    r.m[1] = u.x;
    r.m[5] = u.y;
    r.m[9] = u.z;
    r.m[2] = -f.x;
    r.m[6] = -f.y;
    r.m[10] = -f.z;
    r.m[12] = -lum_vec3_dot(s, eye);
    r.m[13] = -lum_vec3_dot(u, eye);
    r.m[14] = lum_vec3_dot(f, eye);
    return r;
}

lum_mat4 lum_mat4_perspective(float fovy_deg, float aspect, float near, float far)
{
    /* x_c = (f / aspect) x_e, y_c = f y_e, w_c = -z_e with f = cot(fovy / 2);
     * reversed-Z: z_c = A z_e + B with z_c = w_c at z_e = -near (depth 1) and z_c = 0 at
     * z_e = -far (depth 0):
     *   A = near / (far - near), B = near far / (far - near);
     * as far -> infinity: A = 0, B = near, so depth = z_c / w_c = near / distance. */
    float f = 1.0f / tanf(0.5f * fovy_deg * DEG_TO_RAD);
    lum_mat4 r = {{0}};
    r.m[0] = f / aspect;
    r.m[5] = f;
    if (isinf(far)) {
        r.m[10] = 0.0f;
        r.m[14] = near;
    } else {
        r.m[10] = near / (far - near);
        r.m[14] = near * far / (far - near);
    }
    r.m[11] = -1.0f;
    return r;
}

lum_mat4 lum_mat4_ortho(float left, float right, float bottom, float top, float near, float far)
{
    /* glOrtho for x and y; reversed-Z: z_c = (z_e + far) / (far - near), so z = 1 at the
     * near plane (z_e = -near) and 0 at the far one. */
    lum_mat4 r = lum_mat4_identity();
    r.m[0] = 2.0f / (right - left);
    r.m[5] = 2.0f / (top - bottom);
    r.m[10] = 1.0f / (far - near);
    r.m[12] = -(right + left) / (right - left);
    r.m[13] = -(top + bottom) / (top - bottom);
    r.m[14] = far / (far - near);
    return r;
}

bool lum_mat4_normal_matrix(const lum_mat4 *m, lum_mat3 *out)
{
    /* (M^-1)^T of the upper 3x3 is cofactor(M) / det(M); the cofactor matrix alone is
     * already the transposed adjugate, so no explicit transpose is needed. In double: the
     * determinant of a scale by 1e13 (1e39) is beyond a float. */
    const float *a = m->m;
    double m00 = a[0], m01 = a[4], m02 = a[8];
    double m10 = a[1], m11 = a[5], m12 = a[9];
    double m20 = a[2], m21 = a[6], m22 = a[10];
    double c00 = m11 * m22 - m12 * m21, c01 = m12 * m20 - m10 * m22, c02 = m10 * m21 - m11 * m20;
    double c10 = m02 * m21 - m01 * m22, c11 = m00 * m22 - m02 * m20, c12 = m01 * m20 - m00 * m21;
    double c20 = m01 * m12 - m02 * m11, c21 = m02 * m10 - m00 * m12, c22 = m00 * m11 - m01 * m10;
    double det = m00 * c00 + m01 * c01 + m02 * c02;
    if (!(fabs(det) > 0.0) || !isfinite(det)) {
        *out = (lum_mat3){{1, 0, 0, 0, 1, 0, 0, 0, 1}};
        return false;
    }
    double inv = 1.0 / det;
    /* out[row][col] = c[row][col] / det, stored column-major */
    const double c[3][3] = {{c00, c01, c02}, {c10, c11, c12}, {c20, c21, c22}};
    for (int row = 0; row < 3; row++)
        for (int col = 0; col < 3; col++)
            out->m[col * 3 + row] = (float)(c[row][col] * inv);
    return true;
}

lum_vec3 lum_mat3_mul_vec3(const lum_mat3 *m, lum_vec3 v)
{
    const float *a = m->m;
    return (lum_vec3){
        a[0] * v.x + a[3] * v.y + a[6] * v.z,
        a[1] * v.x + a[4] * v.y + a[7] * v.z,
        a[2] * v.x + a[5] * v.y + a[8] * v.z,
    };
}
