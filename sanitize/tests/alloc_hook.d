sanitize/tests/alloc_hook.o: tests/alloc_hook.c
