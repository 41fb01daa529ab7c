sanitize/tests/test_reference.o: tests/test_reference.c \
 include/lumina/image.h include/lumina/error.h include/lumina/reference.h \
 include/lumina/raster.h include/lumina/options.h include/lumina/shader.h \
 include/lumina/lighting.h include/lumina/math.h include/lumina/scene.h \
 include/lumina/mesh.h include/lumina/render.h tests/support/cli_run.h
include/lumina/image.h:
include/lumina/error.h:
include/lumina/reference.h:
include/lumina/raster.h:
include/lumina/options.h:
include/lumina/shader.h:
include/lumina/lighting.h:
include/lumina/math.h:
include/lumina/scene.h:
include/lumina/mesh.h:
include/lumina/render.h:
tests/support/cli_run.h:
