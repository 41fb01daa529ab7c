sanitize/tests/test_hard_lighting.o: tests/test_hard_lighting.c \
 include/lumina/raster.h include/lumina/error.h include/lumina/options.h \
 include/lumina/shader.h include/lumina/lighting.h include/lumina/math.h \
 include/lumina/render.h include/lumina/scene.h include/lumina/mesh.h
include/lumina/raster.h:
include/lumina/error.h:
include/lumina/options.h:
include/lumina/shader.h:
include/lumina/lighting.h:
include/lumina/math.h:
include/lumina/render.h:
include/lumina/scene.h:
include/lumina/mesh.h:
