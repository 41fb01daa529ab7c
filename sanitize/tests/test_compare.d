sanitize/tests/test_compare.o: tests/test_compare.c \
 include/lumina/compare.h include/lumina/error.h include/lumina/image.h \
 tests/support/cli_run.h
include/lumina/compare.h:
include/lumina/error.h:
include/lumina/image.h:
tests/support/cli_run.h:
