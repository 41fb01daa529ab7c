/* context.c: a headless OpenGL context through EGL's surfaceless platform (Mesa's
 * EGL_MESA_platform_surfaceless): no window, no display server, no pbuffer. The frame is
 * drawn into a framebuffer object, so glFinish ends the frame without any copy to the
 * caller (OSMesa copies the whole frame on every glFinish, which would be timed).
 * Which Mesa driver renders is Mesa's choice, steered by its own environment variables
 * (GALLIUM_DRIVER=llvmpipe|softpipe, LP_NUM_THREADS); glref only reports what it got. */
#define GL_GLEXT_PROTOTYPES 1
#include "glref.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bool has_extension(const char *list, const char *name)
{
    size_t n = strlen(name);
    for (const char *p = list; p && (p = strstr(p, name)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0'))
            return true;
    return false;
}

static bool gl_has_extension(const char *name)
{
    GLint count = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &count);
    for (GLint i = 0; i < count; i++) {
        const char *e = (const char *)glGetStringi(GL_EXTENSIONS, (GLuint)i);
        if (e && strcmp(e, name) == 0)
            return true;
    }
    return false;
}

static bool fail(const char *what)
{
    fprintf(stderr, "glref: %s (EGL error 0x%x)\n", what, (unsigned)eglGetError());
    return false;
}

bool glref_context_open(glref_context *c, int width, int height)
{
    *c = (glref_context){.width = width, .height = height};
    const char *client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client || !has_extension(client, "EGL_MESA_platform_surfaceless"))
        return fail("EGL has no EGL_MESA_platform_surfaceless (is Mesa's libegl-mesa0 installed?)");
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!get_platform_display)
        return fail("no eglGetPlatformDisplayEXT");
    EGLDisplay dpy = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    EGLint major, minor;
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, &major, &minor))
        return fail("cannot initialize the surfaceless EGL display");
    c->display = dpy;
    const char *ext = eglQueryString(dpy, EGL_EXTENSIONS);
    if (!has_extension(ext, "EGL_KHR_surfaceless_context"))
        return fail("the display has no EGL_KHR_surfaceless_context");
    if (!eglBindAPI(EGL_OPENGL_API))
        return fail("no desktop OpenGL through EGL");

    /* No config is needed for a context that only ever draws into framebuffer objects. */
    EGLConfig config = (EGLConfig)0; /* EGL_NO_CONFIG_KHR */
    if (!has_extension(ext, "EGL_KHR_no_config_context")) {
        EGLint n = 0;
        const EGLint want[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        if (!eglChooseConfig(dpy, want, &config, 1, &n) || n < 1)
            return fail("no EGL config for desktop OpenGL");
    }
    /* A compatibility profile: fixed-function lighting and GLSL 1.20 built-ins. Asking for
     * no version gets the highest compatibility version the driver offers. */
    const EGLint attribs[] = {EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
    EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, attribs);
    if (ctx == EGL_NO_CONTEXT)
        return fail("cannot create a compatibility-profile OpenGL context");
    c->context = ctx;
    if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx))
        return fail("cannot make the context current without a surface");

    fprintf(stderr, "renderer: %s\n", (const char *)glGetString(GL_RENDERER));
    fprintf(stderr, "version: %s\n", (const char *)glGetString(GL_VERSION));

    GLint gl_major = 0, gl_minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &gl_major);
    glGetIntegerv(GL_MINOR_VERSION, &gl_minor);
    c->clip_control = gl_major > 4 || (gl_major == 4 && gl_minor >= 5) ||
                      gl_has_extension("GL_ARB_clip_control");

    glGenFramebuffers(1, &c->framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, c->framebuffer);
    glGenRenderbuffers(1, &c->color);
    glBindRenderbuffer(GL_RENDERBUFFER, c->color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, c->color);
    /* Float depth as lumina's (reversed-Z z/w in [0, 1], stored as float). */
    glGenRenderbuffers(1, &c->depth);
    glBindRenderbuffer(GL_RENDERBUFFER, c->depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, c->depth);
    GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        fprintf(stderr, "glref: the %dx%d framebuffer object is incomplete (0x%x)\n", width,
                height, (unsigned)status);
        return false;
    }
    glDrawBuffer(GL_COLOR_ATTACHMENT0);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glViewport(0, 0, width, height);
    return true;
}

void glref_context_close(glref_context *c)
{
    if (!c->display)
        return;
    if (c->context) {
        glDeleteRenderbuffers(1, &c->depth);
        glDeleteRenderbuffers(1, &c->color);
        glDeleteFramebuffers(1, &c->framebuffer);
        eglMakeCurrent(c->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(c->display, c->context);
    }
    eglTerminate(c->display);
    *c = (glref_context){0};
}

bool glref_read_pixels(const glref_context *c, uint8_t *rgba)
{
    size_t row = (size_t)c->width * 4;
    uint8_t *bottom_up = malloc(row * (size_t)c->height);
    if (!bottom_up)
        return false;
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, c->width, c->height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up);
    for (int y = 0; y < c->height; y++)
        memcpy(rgba + (size_t)y * row, bottom_up + (size_t)(c->height - 1 - y) * row, row);
    free(bottom_up);
    return glGetError() == GL_NO_ERROR;
}
