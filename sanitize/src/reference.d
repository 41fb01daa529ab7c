sanitize/src/reference.o: src/reference.c include/lumina/reference.h \
 include/lumina/raster.h include/lumina/error.h include/lumina/options.h \
 include/lumina/shader.h include/lumina/lighting.h include/lumina/math.h \
 include/lumina/scene.h include/lumina/mesh.h include/lumina/render.h \
 include/lumina/threads.h
include/lumina/reference.h:
include/lumina/raster.h:
include/lumina/error.h:
include/lumina/options.h:
include/lumina/shader.h:
include/lumina/lighting.h:
include/lumina/math.h:
include/lumina/scene.h:
include/lumina/mesh.h:
include/lumina/render.h:
include/lumina/threads.h:
