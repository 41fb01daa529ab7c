sanitize/src/cli.o: src/cli.c include/lumina/args.h \
 include/lumina/compare.h include/lumina/error.h include/lumina/image.h \
 include/lumina/inspect.h include/lumina/render.h include/lumina/raster.h \
 include/lumina/options.h include/lumina/shader.h \
 include/lumina/lighting.h include/lumina/math.h include/lumina/scene.h \
 include/lumina/mesh.h include/lumina/probe.h include/lumina/reference.h \
 include/lumina/suggest.h
include/lumina/args.h:
include/lumina/compare.h:
include/lumina/error.h:
include/lumina/image.h:
include/lumina/inspect.h:
include/lumina/render.h:
include/lumina/raster.h:
include/lumina/options.h:
include/lumina/shader.h:
include/lumina/lighting.h:
include/lumina/math.h:
include/lumina/scene.h:
include/lumina/mesh.h:
include/lumina/probe.h:
include/lumina/reference.h:
include/lumina/suggest.h:
