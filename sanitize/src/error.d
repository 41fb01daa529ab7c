sanitize/src/error.o: src/error.c include/lumina/error.h
include/lumina/error.h:
