/* png.c: PNG output (and input, for comparisons and tests) through libpng.
 *
 * Output goes to "PATH.tmp-XXXXXX" in the target folder and is renamed over PATH only after
 * libpng has finished and the file is flushed and closed, so a failed or interrupted run
 * leaves any existing PATH as it was (rename is atomic within one filesystem).
 */
#define _POSIX_C_SOURCE 200809L
#include "lumina/image.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* libpng reports errors by longjmp; everything the jump crosses is volatile or static. */
static bool write_png_stream(FILE *f, int width, int height, const uint8_t *rgba, int channels)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    if (!png)
        return false;
    png_infop info = png_create_info_struct(png);
    uint8_t *volatile row = NULL;
    if (!info || setjmp(png_jmpbuf(png))) {
        free(row);
        png_destroy_write_struct(&png, info ? &info : NULL);
        return false;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
                 channels == 4 ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    row = malloc((size_t)width * (size_t)channels);
    if (!row)
        png_error(png, "out of memory");
    for (int y = 0; y < height; y++) {
        const uint8_t *src = &rgba[(size_t)y * width * 4];
        for (int x = 0; x < width; x++)
            memcpy(&row[(size_t)x * channels], &src[(size_t)x * 4], (size_t)channels);
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    free(row);
    png_destroy_write_struct(&png, &info);
    return true;
}

bool lum_png_write(const char *path, int width, int height, const uint8_t *rgba, int channels,
                   lum_error *err)
{
    size_t n = strlen(path);
    char *tmp = malloc(n + sizeof ".tmp-XXXXXX");
    if (!tmp)
        return lum_fail_oom(err, path);
    memcpy(tmp, path, n);
    memcpy(tmp + n, ".tmp-XXXXXX", sizeof ".tmp-XXXXXX");
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int e = errno;
        free(tmp);
        return lum_fail(err, LUM_EXIT_FAILURE, path, 0, 0, "cannot write: %s", strerror(e));
    }
    fchmod(fd, 0644); /* mkstemp creates 0600; an image is for everyone to read */
    FILE *f = fdopen(fd, "wb");
    bool ok = f && write_png_stream(f, width, height, rgba, channels);
    int e = errno;
    if (f) {
        ok = fflush(f) == 0 && ok;
        e = ok ? 0 : (errno ? errno : EIO);
        ok = fclose(f) == 0 && ok;
    } else {
        close(fd);
    }
    if (ok && rename(tmp, path) != 0) {
        e = errno;
        ok = false;
    }
    if (!ok) {
        unlink(tmp);
        free(tmp);
        return lum_fail(err, LUM_EXIT_FAILURE, path, 0, 0, "cannot write: %s",
                        strerror(e ? e : EIO));
    }
    free(tmp);
    return true;
}

bool lum_png_read(const char *path, int *width, int *height, uint8_t **rgba, lum_error *err)
{
    png_image image;
    memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path))
        return lum_fail(err, LUM_EXIT_BAD_INPUT, path, 0, 0, "cannot read PNG: %s",
                        image.message);
    image.format = PNG_FORMAT_RGBA;
    size_t size = PNG_IMAGE_SIZE(image);
    uint8_t *buf = malloc(size);
    if (!buf) {
        png_image_free(&image);
        return lum_fail_oom(err, path);
    }
    if (!png_image_finish_read(&image, NULL, buf, 0, NULL)) {
        free(buf);
        return lum_fail(err, LUM_EXIT_BAD_INPUT, path, 0, 0, "cannot read PNG: %s",
                        image.message);
    }
    *width = (int)image.width;
    *height = (int)image.height;
    *rgba = buf;
    return true;
}
