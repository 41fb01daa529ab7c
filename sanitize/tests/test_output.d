sanitize/tests/test_output.o: tests/test_output.c tests/support/cli_run.h
tests/support/cli_run.h:
