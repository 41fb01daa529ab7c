sanitize/src/math.o: src/math.c include/lumina/math.h
include/lumina/math.h:
