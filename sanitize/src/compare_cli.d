sanitize/src/compare_cli.o: src/compare_cli.c include/lumina/args.h \
 include/lumina/compare.h include/lumina/error.h include/lumina/image.h \
 include/lumina/suggest.h
include/lumina/args.h:
include/lumina/compare.h:
include/lumina/error.h:
include/lumina/image.h:
include/lumina/suggest.h:
