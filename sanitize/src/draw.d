sanitize/src/draw.o: src/draw.c include/lumina/raster.h \
 include/lumina/error.h include/lumina/options.h include/lumina/shader.h \
 include/lumina/lighting.h include/lumina/math.h include/lumina/threads.h
include/lumina/raster.h:
include/lumina/error.h:
include/lumina/options.h:
include/lumina/shader.h:
include/lumina/lighting.h:
include/lumina/math.h:
include/lumina/threads.h:
