sanitize/tests/test_lighting_batch.o: tests/test_lighting_batch.c \
 include/lumina/lighting.h include/lumina/math.h include/lumina/raster.h \
 include/lumina/error.h include/lumina/options.h include/lumina/shader.h \
 include/lumina/render.h include/lumina/scene.h include/lumina/mesh.h
include/lumina/lighting.h:
include/lumina/math.h:
include/lumina/raster.h:
include/lumina/error.h:
include/lumina/options.h:
include/lumina/shader.h:
include/lumina/render.h:
include/lumina/scene.h:
include/lumina/mesh.h:
