sanitize/tests/support/hard_raster.o: tests/support/hard_raster.c \
 tests/support/hard_raster.h include/lumina/raster.h \
 include/lumina/error.h include/lumina/options.h include/lumina/shader.h \
 include/lumina/lighting.h include/lumina/math.h
tests/support/hard_raster.h:
include/lumina/raster.h:
include/lumina/error.h:
include/lumina/options.h:
include/lumina/shader.h:
include/lumina/lighting.h:
include/lumina/math.h:
