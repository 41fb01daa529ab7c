sanitize/src/options.o: src/options.c include/lumina/options.h
include/lumina/options.h:
