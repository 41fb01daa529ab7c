sanitize/src/args.o: src/args.c include/lumina/args.h
include/lumina/args.h:
