sanitize/tests/test_obj.o: tests/test_obj.c include/lumina/mesh.h \
 include/lumina/error.h include/lumina/lighting.h include/lumina/math.h
include/lumina/mesh.h:
include/lumina/error.h:
include/lumina/lighting.h:
include/lumina/math.h:
