sanitize/tests/support/cli_run.o: tests/support/cli_run.c \
 tests/support/cli_run.h
tests/support/cli_run.h:
