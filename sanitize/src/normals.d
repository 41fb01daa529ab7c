sanitize/src/normals.o: src/normals.c include/lumina/mesh.h \
 include/lumina/error.h include/lumina/lighting.h include/lumina/math.h
include/lumina/mesh.h:
include/lumina/error.h:
include/lumina/lighting.h:
include/lumina/math.h:
