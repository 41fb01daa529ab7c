# lumina: a CPU rasterizer with the OpenGL fixed-function lighting equation.
#   make            build ./lumina
#   make run        render every scene in scenes/ into out/
#   make test       build and run the cmocka suite (SANITIZE=1: with ASan + UBSan)
#   make gallery    labelled contact sheets of the lab and shading comparisons in out/
#   make clean
# WERROR=1 (set by .ci/run) turns warnings into errors.

CC      ?= cc
PKG_CONFIG ?= pkg-config
SANITIZE ?= 0
WERROR  ?= 0

# -ffp-contract=off: no fused multiply-add contraction, so pixels are the same on every
# compiler and CPU (golden values and thread-count invariance depend on it).
# -fno-tree-slp-vectorize: GCC's straight-line vectorizer packs the three floats of a
# lum_vec3 into 4-lane instructions whose fourth lane is whatever the stack held; the
# result is discarded, but with the tests' floating-point traps on, a signalling NaN there
# raised FE_INVALID at random (2 runs in 300 of test_render). Loop vectorization, which
# the fragment batches rely on, stays on; the cost was measured at none (commit message).
# -fvect-cost-model=dynamic: GCC's -O2 default ("very cheap") vectorizes only loops whose
# trip count is known; the batch loops run over count fragments. Vectorizing a loop does
# not reorder any float operation (no -ffast-math), so the pixels stay the same.
# -fno-math-errno: sqrtf becomes one instruction (no errno branch), which the batch loops
# need to vectorize; lumina never reads errno after a maths function.
CFLAGS  ?= -O2
override CFLAGS += -std=c11 -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
           -ffp-contract=off -fno-tree-slp-vectorize -fvect-cost-model=dynamic -fno-math-errno \
           -Iinclude -MMD -MP
LDLIBS  += -lm -lpthread

ifeq ($(WERROR),1)
override CFLAGS += -Werror
endif

ifeq ($(SANITIZE),1)
BUILD   := build/sanitize
override CFLAGS += -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
LDFLAGS += -fsanitize=address,undefined
else
BUILD   := build/release
endif

# Missing libraries are installed (Debian/Ubuntu, as root) or named, before any compile.
DEPS_STAMP := build/.deps-ok
$(DEPS_STAMP):
	@$(PKG_CONFIG) --exists libpng cmocka 2>/dev/null || scripts/install-deps.sh
	@mkdir -p build && touch $@

PNG_CFLAGS = $(shell $(PKG_CONFIG) --cflags libpng 2>/dev/null)
PNG_LIBS   = $(shell $(PKG_CONFIG) --libs libpng 2>/dev/null)
CMOCKA_CFLAGS = $(shell $(PKG_CONFIG) --cflags cmocka 2>/dev/null)
CMOCKA_LIBS   = $(shell $(PKG_CONFIG) --libs cmocka 2>/dev/null)

LIB_SRC  := $(filter-out src/cli.c,$(wildcard src/*.c))
LIB_OBJ  := $(LIB_SRC:src/%.c=$(BUILD)/src/%.o)
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_SUPPORT := $(wildcard tests/support/*.c)
TEST_SUPPORT_OBJ := $(TEST_SUPPORT:tests/support/%.c=$(BUILD)/tests/support/%.o)
SCENES   := $(wildcard scenes/*.scene)

.PHONY: all run test gallery clean deps
# Keep the test objects that make would delete as intermediates of the pattern chain (not
# .SECONDARY with no targets: that also stops missing files from being rebuilt).
.PRECIOUS: $(BUILD)/tests/%.o
all: lumina

deps: $(DEPS_STAMP)

lumina: $(BUILD)/lumina
	@cp $< $@

$(BUILD)/lumina: $(LIB_OBJ) $(BUILD)/src/cli.o
	$(CC) $(LDFLAGS) -o $@ $^ $(PNG_LIBS) $(LDLIBS)

$(BUILD)/src/%.o: src/%.c Makefile | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(PNG_CFLAGS) -c -o $@ $<

$(BUILD)/tests/support/%.o: tests/support/%.c Makefile | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(CMOCKA_CFLAGS) -Itests -c -o $@ $<

$(BUILD)/tests/%.o: tests/%.c Makefile | $(DEPS_STAMP)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(CMOCKA_CFLAGS) -Itests -c -o $@ $<

$(BUILD)/tests/test_%: $(BUILD)/tests/test_%.o $(TEST_SUPPORT_OBJ) $(LIB_OBJ)
	$(CC) $(LDFLAGS) -o $@ $^ $(CMOCKA_LIBS) $(PNG_LIBS) $(LDLIBS)

# Every suite runs (a failure does not stop the others); the script ends with cmocka's
# summary of the last suite and a total line, and fails if any suite failed.
# The command-line suite runs the binary, so the binary is built first.
test: $(TEST_BIN) $(if $(wildcard src/cli.c),$(BUILD)/lumina)
	@LUMINA=$(BUILD)/lumina scripts/run-tests.sh $(TEST_BIN)

run: lumina
	@mkdir -p out
	@for s in $(SCENES); do \
	  echo "render $$s"; ./lumina render "$$s" || exit 1; \
	done

# Contact sheets of the comparison sets (needs ImageMagick's montage).
gallery: lumina
	@scripts/gallery.sh

clean:
	rm -rf build lumina

-include $(LIB_OBJ:.o=.d) $(BUILD)/src/cli.d $(TEST_BIN:=.d)
