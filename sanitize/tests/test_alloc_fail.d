sanitize/tests/test_alloc_fail.o: tests/test_alloc_fail.c \
 tests/support/cli_run.h
tests/support/cli_run.h:
