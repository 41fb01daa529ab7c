sanitize/src/lighting_batch.o: src/lighting_batch.c \
 include/lumina/lighting.h include/lumina/math.h
include/lumina/lighting.h:
include/lumina/math.h:
