/* cli_run.h: running the lumina command from a test and reading what it left behind
 * (test_bad_inputs, test_output, test_alloc_fail, test_cli, test_compare). */
#ifndef LUMINA_TESTS_CLI_RUN_H
#define LUMINA_TESTS_CLI_RUN_H

#include <stdbool.h>
#include <stddef.h>

/* The binary `make test` built ($LUMINA, default ./lumina). */
const char *cli_lumina(void);

/* Run `command` (a shell command line; stdout to /dev/null, stdin from /dev/null) with its
 * stderr captured into err (NUL-terminated, cut at err_size - 1). Returns the exit status,
 * or 128 + the signal number when killed by one. */
int cli_run(const char *command, char *err, size_t err_size);

/* Whether err is exactly one line "lumina: FILE:LINE:COL: message\n" or
 * "lumina: FILE: message\n" with FILE the given file (any file when NULL). */
bool cli_one_diagnostic(const char *err, const char *file);

/* The whole file into a malloc'd buffer (*size bytes), or NULL. */
char *cli_read_file(const char *path, size_t *size);
bool cli_write_file(const char *path, const void *data, size_t size);
bool cli_exists(const char *path);

/* A fresh folder /tmp/lumina-TAG-XXXXXX into dir (size bytes), for a suite's files; true
 * on success. cli_remove_dir removes it with everything in it. */
bool cli_make_dir(char *dir, size_t size, const char *tag);
bool cli_remove_dir(const char *dir);

/* How many entries of `dir` (other than . and ..) hold `part` in their name. */
int cli_count_entries(const char *dir, const char *part);

#endif
