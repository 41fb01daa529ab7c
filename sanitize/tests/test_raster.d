sanitize/tests/test_raster.o: tests/test_raster.c include/lumina/raster.h \
 include/lumina/error.h include/lumina/options.h include/lumina/shader.h \
 include/lumina/lighting.h include/lumina/math.h \
 tests/support/hard_raster.h
include/lumina/raster.h:
include/lumina/error.h:
include/lumina/options.h:
include/lumina/shader.h:
include/lumina/lighting.h:
include/lumina/math.h:
tests/support/hard_raster.h:
