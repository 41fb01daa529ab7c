sanitize/tests/test_cli.o: tests/test_cli.c tests/support/cli_run.h
tests/support/cli_run.h:
