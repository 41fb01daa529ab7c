sanitize/tests/test_inspect.o: tests/test_inspect.c \
 include/lumina/inspect.h include/lumina/render.h include/lumina/raster.h \
 include/lumina/error.h include/lumina/options.h include/lumina/shader.h \
 include/lumina/lighting.h include/lumina/math.h include/lumina/scene.h \
 include/lumina/mesh.h include/lumina/probe.h
include/lumina/inspect.h:
include/lumina/render.h:
include/lumina/raster.h:
include/lumina/error.h:
include/lumina/options.h:
include/lumina/shader.h:
include/lumina/lighting.h:
include/lumina/math.h:
include/lumina/scene.h:
include/lumina/mesh.h:
include/lumina/probe.h:
