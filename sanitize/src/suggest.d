sanitize/src/suggest.o: src/suggest.c include/lumina/suggest.h
include/lumina/suggest.h:
