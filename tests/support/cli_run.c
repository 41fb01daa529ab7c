/* cli_run.c: see cli_run.h. */
#define _POSIX_C_SOURCE 200809L
#include "support/cli_run.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

const char *cli_lumina(void)
{
    const char *p = getenv("LUMINA");
    return p && *p ? p : "./lumina";
}

int cli_run(const char *command, char *err, size_t err_size)
{
    char err_path[] = "/tmp/lumina-stderr-XXXXXX";
    int fd = mkstemp(err_path);
    if (fd < 0)
        return -1;
    close(fd);
    size_t n = strlen(command) + strlen(err_path) + 64;
    char *cmd = malloc(n);
    if (!cmd)
        return -1;
    snprintf(cmd, n, "%s >/dev/null 2>'%s' </dev/null", command, err_path);
    int status = system(cmd);
    free(cmd);
    size_t size = 0;
    char *text = cli_read_file(err_path, &size);
    unlink(err_path);
    size_t k = text ? (size < err_size - 1 ? size : err_size - 1) : 0;
    if (text)
        memcpy(err, text, k);
    err[k] = '\0';
    free(text);
    if (status == -1)
        return -1;
    if (WIFEXITED(status))
        return WEXITSTATUS(status);
    return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

static const char *skip_digits(const char *p)
{
    if (*p < '0' || *p > '9')
        return NULL;
    while (*p >= '0' && *p <= '9')
        p++;
    return p;
}

bool cli_one_diagnostic(const char *err, const char *file)
{
    size_t len = strlen(err);
    if (len < 2 || err[len - 1] != '\n' || memchr(err, '\n', len - 1) != NULL)
        return false; /* exactly one line */
    if (strncmp(err, "lumina: ", 8) != 0)
        return false;
    const char *p = err + 8;
    if (file) {
        size_t f = strlen(file);
        if (strncmp(p, file, f) != 0 || p[f] != ':')
            return false;
        p += f + 1;
    } else {
        p = strchr(p, ':');
        if (!p)
            return false;
        p++;
    }
    if (*p >= '0' && *p <= '9') { /* LINE:COL: */
        p = skip_digits(p);
        if (!p || *p != ':' || !(p = skip_digits(p + 1)) || *p != ':')
            return false;
        p++;
    }
    return p[0] == ' ' && p[1] != '\0' && p[1] != '\n' && p[1] != ' ';
}

char *cli_read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        n += fread(buf + n, 1, cap - n, f);
        if (n < cap)
            break;
        char *b = realloc(buf, cap * 2);
        if (!b) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = b;
        cap *= 2;
    }
    bool failed = ferror(f) != 0;
    fclose(f);
    if (failed) {
        free(buf);
        return NULL;
    }
    if (size)
        *size = n;
    return buf;
}

bool cli_write_file(const char *path, const void *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return false;
    bool ok = fwrite(data, 1, size, f) == size;
    return fclose(f) == 0 && ok;
}

bool cli_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

int cli_count_entries(const char *dir, const char *part)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0 && strstr(e->d_name, part))
            n++;
    closedir(d);
    return n;
}

bool cli_make_dir(char *dir, size_t size, const char *tag)
{
    snprintf(dir, size, "/tmp/lumina-%s-XXXXXX", tag);
    return mkdtemp(dir) != NULL;
}

bool cli_remove_dir(const char *dir)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0;
}
