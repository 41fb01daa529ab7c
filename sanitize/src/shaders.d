sanitize/src/shaders.o: src/shaders.c include/lumina/shader.h \
 include/lumina/lighting.h include/lumina/math.h include/lumina/options.h
include/lumina/shader.h:
include/lumina/lighting.h:
include/lumina/math.h:
include/lumina/options.h:
