sanitize/src/compare.o: src/compare.c include/lumina/compare.h \
 include/lumina/error.h
include/lumina/compare.h:
include/lumina/error.h:
