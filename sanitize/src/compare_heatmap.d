sanitize/src/compare_heatmap.o: src/compare_heatmap.c \
 include/lumina/compare.h include/lumina/error.h include/lumina/image.h
include/lumina/compare.h:
include/lumina/error.h:
include/lumina/image.h:
