sanitize/src/scene.o: src/scene.c include/lumina/scene.h \
 include/lumina/error.h include/lumina/lighting.h include/lumina/math.h \
 include/lumina/mesh.h include/lumina/options.h include/lumina/suggest.h
include/lumina/scene.h:
include/lumina/error.h:
include/lumina/lighting.h:
include/lumina/math.h:
include/lumina/mesh.h:
include/lumina/options.h:
include/lumina/suggest.h:
