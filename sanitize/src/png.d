sanitize/src/png.o: src/png.c include/lumina/image.h \
 include/lumina/error.h /usr/include/libpng16/png.h \
 /usr/include/libpng16/pnglibconf.h /usr/include/libpng16/pngconf.h
include/lumina/image.h:
include/lumina/error.h:
/usr/include/libpng16/png.h:
/usr/include/libpng16/pnglibconf.h:
/usr/include/libpng16/pngconf.h:
