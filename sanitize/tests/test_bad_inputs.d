sanitize/tests/test_bad_inputs.o: tests/test_bad_inputs.c \
 tests/support/cli_run.h
tests/support/cli_run.h:
