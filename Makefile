# raycost — predicts what a Radiance render will cost.
#   make            build ./raycost
#   make test       run the whole suite (prints "N passed, N failed")
#   make check      the same suite under ASan+UBSan
#   make bench      speed figures (never part of the tests)
#   make install PREFIX=/usr/local

CC      ?= cc
PREFIX  ?= /usr/local
OPT     ?= -O2
CFLAGS  ?= $(OPT) -g
XCFLAGS  = -std=c11 -D_GNU_SOURCE -Wall -Wextra -ffp-contract=off -pthread -I.
LDLIBS   = -lm -pthread
BUILD   ?= build
# make MPI=1 BUILD=build-mpi build-mpi/raycost: `raycost trace` under mpirun
ifeq ($(MPI),1)
CC       = mpicc
XCFLAGS += -DRAYCOST_MPI
endif

# == nothing below this line needs changing ===================================
MODULES  = rad octree estimate trace calibrate models
LIBSRC   = $(foreach m,$(MODULES),$(wildcard $(m)/*.c))
LIBOBJ   = $(LIBSRC:%.c=$(BUILD)/%.o)
TESTSRC  = $(wildcard test/*.c)
TESTOBJ  = $(TESTSRC:%.c=$(BUILD)/%.o)
HDRS     = $(wildcard */*.h)

all: raycost

raycost: $(BUILD)/raycost
	cp $< $@.tmp && mv -f $@.tmp $@

$(BUILD)/raycost: $(BUILD)/raycost.o $(LIBOBJ)
	$(CC) $(CFLAGS) $(XCFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/%.o: %.c $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(XCFLAGS) -c -o $@ $<

# The test registry: every TEST(name) in test/*.c, found by grep, so
# adding a test never means editing a list.
$(BUILD)/test/registry.h: $(TESTSRC)
	@mkdir -p $(dir $@)
	grep -ho '^TEST([a-z0-9_]*)' $(TESTSRC) | sed 's/^TEST(\(.*\))/T(\1)/' > $@

$(BUILD)/test/main.o: $(BUILD)/test/registry.h
$(BUILD)/test/%.o: XCFLAGS += -I$(BUILD)/test

$(BUILD)/runtests: $(TESTOBJ) $(LIBOBJ)
	$(CC) $(CFLAGS) $(XCFLAGS) -o $@ $^ $(LDLIBS)

test: $(BUILD)/raycost $(BUILD)/runtests
	RAYCOST=$(CURDIR)/$(BUILD)/raycost $(BUILD)/runtests $(T)

check:
	$(MAKE) BUILD=build-check OPT=-O1 \
	  CFLAGS="-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" test

bench: $(BUILD)/raycost
	test/bench.sh $(BUILD)/raycost

# the validation study (issue 9): docs/study/, about 5-8 minutes on 2 cores
study: raycost
	./raycost study -o docs/study

# raycost's rpict prediction against the committed reference renders:
# docs/rpict-study.md (about 10 minutes on 2 cores; needs ../shared)
rpict-study: raycost
	python3 test/rpict_study.py docs/rpict-study.md

# raycost's rtrace prediction (rays, CPU seconds) against the committed
# reference runs: docs/rtrace-study.md (a few minutes on 2 cores; needs ../shared)
rtrace-study: raycost
	python3 test/rtrace_study.py docs/rtrace-study.md

# every row of rpict's reference tables against ours: docs/rpict-table.md
rpict-table: raycost
	test/rpict_table.sh ./raycost > docs/rpict-table.md.tmp && mv -f docs/rpict-table.md.tmp docs/rpict-table.md

install: raycost
	install -d $(DESTDIR)$(PREFIX)/bin
	install -m 755 raycost $(DESTDIR)$(PREFIX)/bin/raycost

clean:
	rm -rf build build-check build-fuzz raycost

.PHONY: all test check bench study rpict-study rtrace-study rpict-table install clean

# == fuzzing (clang's libFuzzer): make fuzz FUZZ_TIME=60 =====================
FUZZ_TIME ?= 60
FUZZERS   = $(patsubst test/fuzz/fz_%.c,build-fuzz/fz_%,$(wildcard test/fuzz/fz_*.c))
FUZZFLAGS = -O1 -g -fsanitize=fuzzer,address,undefined -std=c11 -D_GNU_SOURCE -ffp-contract=off -pthread -I.

FUZZOBJ   = $(LIBSRC:%.c=build-fuzz/obj/%.o)

# Module objects are compiled once (instrumented, no libFuzzer main) and
# linked into every target.
build-fuzz/obj/%.o: %.c
	@mkdir -p $(dir $@)
	clang $(subst fuzzer,fuzzer-no-link,$(FUZZFLAGS)) -MMD -MP -c -o $@ $<
-include $(wildcard build-fuzz/obj/*/*.d)

build-fuzz/fz_%: test/fuzz/fz_%.c test/fuzz/fzutil.h $(FUZZOBJ) $(HDRS)
	clang $(FUZZFLAGS) -o $@ $< $(FUZZOBJ) -lm

# One run per target, so `make -j2 fuzz` fuzzes two at a time.
FUZZRUNS  = $(FUZZERS:%=%.run)
fuzz: $(FUZZRUNS)
$(FUZZRUNS): build-fuzz/%.run: build-fuzz/%
	test/fuzz/run.sh $(FUZZ_TIME) $<

.PRECIOUS: build-fuzz/obj/%.o
.PHONY: fuzz $(FUZZRUNS)

# == valgrind: the CLI on a representative set of commands, zero errors and leaks
valgrind: $(BUILD)/raycost
	test/valgrind.sh $(BUILD)/raycost

.PHONY: valgrind
