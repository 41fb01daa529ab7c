sanitize/tests/test_lighting.o: tests/test_lighting.c \
 include/lumina/lighting.h include/lumina/math.h
include/lumina/lighting.h:
include/lumina/math.h:
