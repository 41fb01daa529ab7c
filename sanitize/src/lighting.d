sanitize/src/lighting.o: src/lighting.c include/lumina/lighting.h \
 include/lumina/math.h
include/lumina/lighting.h:
include/lumina/math.h:
