sanitize/src/threads.o: src/threads.c include/lumina/threads.h \
 include/lumina/options.h
include/lumina/threads.h:
include/lumina/options.h:
