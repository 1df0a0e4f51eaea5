# amplan: one entry point to build, test, run and install.
#
#   make          build ./amplan, the core library and every plugin
#   make run      install missing packages, build, plan the default task
#   make test     install missing packages, build under ASan+UBSan, run every test
#   make deps     install the Debian 12 packages that are missing
#   make bench    measure speed: table on stdout, build/bench/bench.json (README, "Performance"),
#                 then the planner comparison, build/bench/planners.md (README, "Planners")
#                 and the simplifier's plan lengths: build/bench/simplify.json
#   make bench-learned  the learned-module experiment (README)
#   make paper    the paper's findings as experiments, table on stdout, files in results/
#   make fuzz     libFuzzer harnesses (tests/fuzz/), FUZZ_TIME seconds each (default 60)
#   make test-valgrind  the end-to-end runs under valgrind: no leaks, no errors
#   make mutate   apply tests/mutations.txt's small bugs one at a time to a scratch
#                 copy (build/mutate/tree) and check a test catches each (slow)
#   make deps-mpi  Open MPI and OMPL's benchmark tools: build/amplan-mpi for
#                 sweeps under mpirun, and the MPI and OMPL-log tests
#   make install  install amplan, the plugins, the headers, the LCM types, the
#                 robot models, the example tasks and amplan.pc under $(PREFIX)
#                 (bindir, libdir, datadir, includedir, plugindir; staged under
#                 $(DESTDIR) if given)
#   make uninstall  remove what make install put there
#   make clean    remove build outputs
#
# Plugins are discovered: every folder plugins/<kind>_<name>/ and robots/<name>/
# with C or C++ sources becomes $(BUILD)/<folder>/<name>.so. Tests are
# discovered: every tests/test_*.c becomes one cmocka executable.

BUILD ?= build
SAN ?= 0
PREFIX ?= /usr/local
DESTDIR ?=
DEFAULT_TASK ?= modified_ladder.yaml
DEFAULT_ROBOT ?= libra

CC ?= cc
CXX ?= c++
# Override the make defaults (cc / g++ are fine, but be explicit).
ifeq ($(origin CC),default)
CC := cc
endif
ifeq ($(origin CXX),default)
CXX := c++
endif

ROOT := $(CURDIR)
VERSION := 0.1.0
# The usual installation folders (GNU coding standards' names).
bindir ?= $(PREFIX)/bin
libdir ?= $(PREFIX)/lib
datadir ?= $(PREFIX)/share
includedir ?= $(PREFIX)/include
plugindir ?= $(libdir)/amplan/plugins
pkgconfigdir ?= $(libdir)/pkgconfig
PLUGIN_INSTALL_DIR := $(plugindir)
DATA_INSTALL_DIR := $(datadir)/amplan

OPT := -O2
SANFLAGS :=
ifeq ($(SAN),1)
OPT := -O1
SANFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
endif

WARN := -Wall -Wextra -Wpedantic -Werror
DEFS := -D_GNU_SOURCE -DAM_BUILD_DIR='"$(ROOT)/$(BUILD)"' -DAM_SRC_DIR='"$(ROOT)"' \
        -DAM_PLUGIN_INSTALL_DIR='"$(PLUGIN_INSTALL_DIR)"' -DAM_VERSION='"$(VERSION)"' \
        -DAM_BIN_DIR='"$(bindir)"' -DAM_DATA_DIR='"$(DATA_INSTALL_DIR)"'

# Lazily expanded: pkg-config is only asked when a recipe needs it, so
# `make deps` works before the packages exist.
YAML_CFLAGS = $(shell pkg-config --cflags yaml-0.1)
YAML_LIBS = $(shell pkg-config --libs yaml-0.1)
BOX2D_CFLAGS = $(shell pkg-config --cflags box2d)
BOX2D_LIBS = $(shell pkg-config --libs box2d)
CMOCKA_CFLAGS = $(shell pkg-config --cflags cmocka)
CMOCKA_LIBS = $(shell pkg-config --libs cmocka)
LCM_CFLAGS = $(shell pkg-config --cflags lcm)
LCM_LIBS = $(shell pkg-config --libs lcm)

CFLAGS_ALL = -std=c17 $(OPT) -g $(WARN) $(SANFLAGS) -fPIC -MMD -MP -Icore/include $(DEFS)
CXXFLAGS_ALL = -std=c++17 $(OPT) -g $(WARN) $(SANFLAGS) -fPIC -MMD -MP -Icore/include $(DEFS)
# plugins/shared/: header-only helpers several plugins include (they link nothing shared).
PLUGIN_FLAGS = -fvisibility=hidden -Iplugins/shared
PLUGIN_LDFLAGS = -shared $(SANFLAGS) -Wl,--version-script=$(ROOT)/core/plugin.map
# -z defs proves a plugin links against nothing of the core; sanitizer builds
# leave the sanitizer runtime undefined in shared objects, so only release.
ifeq ($(SAN),0)
PLUGIN_LDFLAGS += -Wl,-z,defs
endif
LDFLAGS_ALL = $(SANFLAGS)

# ---- Debian packages ------------------------------------------------------
PKGS_RUN := build-essential pkg-config libyaml-dev libbox2d-dev liblcm-dev liblcm-bin libglib2.0-dev python3
PKGS_TEST := libcmocka-dev libglpk-dev binutils chromium
PKGS_FUZZ := clang
PKGS_VALGRIND := valgrind
PKGS_SPY := liblcm-java libjchart2d-java default-jre-headless default-jdk-headless xvfb

PKGS_MPI := openmpi-bin libopenmpi-dev ompl-demos

# The MPI helper is built when Open MPI's compiler wrapper is installed.
MPICC ?= mpicc
AMPLAN_MPI := $(if $(shell command -v $(MPICC) 2>/dev/null),$(BUILD)/amplan-mpi)

# ---- sources ----------------------------------------------------------------
# LCM message types: C generated from core/lcm/*.lcm under $(BUILD)/lcm
# (never in the tree), built into the core library.
LCM_TYPES := $(wildcard core/lcm/*.lcm)
LCM_GEN_DIR := $(BUILD)/lcm
LCM_GEN_C := $(LCM_TYPES:core/lcm/%.lcm=$(LCM_GEN_DIR)/amplan_%.c)
LCM_GEN_H := $(LCM_GEN_C:.c=.h)
LCM_GEN_OBJS := $(LCM_GEN_C:.c=.o)
LCM_INC = $(LCM_CFLAGS) -I$(LCM_GEN_DIR)

CORE_SRCS := $(filter-out core/src/main.c,$(wildcard core/src/*.c))
CORE_OBJS := $(CORE_SRCS:%.c=$(BUILD)/%.o) $(LCM_GEN_OBJS)
CORE_LIB := $(BUILD)/libamplan_core.a
CORE_LIBS = $(YAML_LIBS) $(LCM_LIBS) -ldl -lm -lpthread

PLUGIN_DIRS := $(patsubst %/,%,$(sort $(dir $(wildcard plugins/*/*.c plugins/*/*.cpp robots/*/*.c robots/*/*.cpp))))
plugin_so = $(BUILD)/$(1)/$(notdir $(1)).so
PLUGINS := $(foreach d,$(PLUGIN_DIRS),$(call plugin_so,$(d)))

# Extra compile flags and libraries per plugin folder name.
CFLAGS_sim_box2d = $(BOX2D_CFLAGS)
LIBS_sim_box2d = $(BOX2D_LIBS)

FIXTURE_SRCS := $(wildcard tests/fixtures/plugins/*.c)
FIXTURES := $(FIXTURE_SRCS:tests/fixtures/plugins/%.c=$(BUILD)/tests/fixtures/plugins/%.so)

TEST_SRCS := $(wildcard tests/test_*.c)
TESTS := $(TEST_SRCS:tests/%.c=$(BUILD)/tests/%)
TEST_SUPPORT_SRCS := $(wildcard tests/support/*.c)
TEST_SUPPORT_OBJS := $(TEST_SUPPORT_SRCS:%.c=$(BUILD)/%.o)

.PHONY: all run test check deps deps-run deps-test deps-spy spy bench bench-learned paper geometry-study clean install uninstall tests-build \
        plugins fixtures mutate \
        fuzz fuzz-build deps-fuzz test-valgrind deps-valgrind deps-mpi
.DEFAULT_GOAL := all

all: $(BUILD)/amplan $(PLUGINS) amplan-link $(AMPLAN_MPI)

# ./amplan at the top level is the release build.
amplan-link: $(BUILD)/amplan
	@if [ "$(BUILD)" = "build" ]; then ln -sf $(BUILD)/amplan amplan; fi

$(BUILD)/%.o: %.c Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(YAML_CFLAGS) $(LCM_INC) -c $< -o $@

# lcm-gen writes one .c and .h per type; its C is not -Wpedantic clean
# (function pointers as void *), so it is compiled without our warnings,
# and LCM's copy of an empty array is memcpy(NULL, NULL, 0), which UBSan's
# nonnull check would stop.
$(LCM_GEN_DIR)/amplan_%.c $(LCM_GEN_DIR)/amplan_%.h: core/lcm/%.lcm
	@mkdir -p $(LCM_GEN_DIR)
	lcm-gen -c --c-cpath $(LCM_GEN_DIR) --c-hpath $(LCM_GEN_DIR) $<
$(LCM_GEN_OBJS): %.o: %.c $(LCM_GEN_H) Makefile
	$(CC) -std=gnu17 $(OPT) -g $(SANFLAGS) $(if $(SANFLAGS),-fno-sanitize=nonnull-attribute) -fPIC -w $(LCM_INC) -c $< -o $@
# Sources that include the generated headers.
$(BUILD)/core/src/broadcast.o: | $(LCM_GEN_H)
$(BUILD)/core/src/sweep_pool.o: | $(LCM_GEN_H)

# The installation folders are compiled into the loader and paths.c: rebuild
# them when PREFIX or a folder changes (make install PREFIX=... after a plain make).
INSTALL_DIRS_TEXT = $(PLUGIN_INSTALL_DIR) $(bindir) $(DATA_INSTALL_DIR)
$(BUILD)/plugin_dir.txt: FORCE
	@mkdir -p $(dir $@)
	@echo '$(INSTALL_DIRS_TEXT)' | cmp -s - $@ || echo '$(INSTALL_DIRS_TEXT)' > $@
$(BUILD)/core/src/loader.o $(BUILD)/core/src/paths.o: $(BUILD)/plugin_dir.txt
.PHONY: FORCE
FORCE:

$(CORE_LIB): $(CORE_OBJS)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/amplan: $(BUILD)/core/src/main.o $(CORE_LIB)
	$(CC) $(LDFLAGS_ALL) -rdynamic -o $@ $^ $(CORE_LIBS)

# amplan-mpi: sweeps over MPI ranks (README, "Sweeps"), only where mpicc
# exists (make deps-mpi), so amplan itself never links MPI; amplan --sweep
# under mpirun hands over to it.
MPI_SRCS := $(wildcard core/mpi/*.c)
$(BUILD)/amplan-mpi: $(MPI_SRCS) $(wildcard core/mpi/*.h) $(CORE_LIB) Makefile
	$(MPICC) $(CFLAGS_ALL) $(YAML_CFLAGS) $(LCM_INC) -Icore/src -Icore/mpi -o $@ $(MPI_SRCS) \
	    $(CORE_LIB) $(CORE_LIBS)

# One rule set per plugin folder.
define PLUGIN_RULES
$(1)_NAME := $(notdir $(1))
$(1)_CSRCS := $(wildcard $(1)/*.c)
$(1)_CXXSRCS := $(wildcard $(1)/*.cpp)
$(1)_OBJS := $$($(1)_CSRCS:%.c=$(BUILD)/%.pic.o) $$($(1)_CXXSRCS:%.cpp=$(BUILD)/%.pic.o)
$(BUILD)/$(1)/%.pic.o: $(1)/%.c Makefile
	@mkdir -p $$(dir $$@)
	$$(CC) $$(CFLAGS_ALL) $$(PLUGIN_FLAGS) -I$(1) $$(CFLAGS_$(notdir $(1))) -c $$< -o $$@
$(BUILD)/$(1)/%.pic.o: $(1)/%.cpp Makefile
	@mkdir -p $$(dir $$@)
	$$(CXX) $$(CXXFLAGS_ALL) $$(PLUGIN_FLAGS) -fvisibility-inlines-hidden -I$(1) $$(CFLAGS_$(notdir $(1))) -c $$< -o $$@
$(call plugin_so,$(1)): $$($(1)_OBJS) core/plugin.map
	$(if $(wildcard $(1)/*.cpp),$$(CXX),$$(CC)) $$(PLUGIN_LDFLAGS) -o $$@ $$($(1)_OBJS) $$(LIBS_$(notdir $(1))) -lm
# The plugin's objects as an archive, for tests of its internals.
$(BUILD)/$(1)/lib$(notdir $(1)).a: $$($(1)_OBJS)
	rm -f $$@ && ar rcs $$@ $$^
endef
$(foreach d,$(PLUGIN_DIRS),$(eval $(call PLUGIN_RULES,$(d))))

$(BUILD)/tests/fixtures/plugins/%.so: tests/fixtures/plugins/%.c Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(PLUGIN_FLAGS) -shared $(SANFLAGS) -o $@ $< -lm

# Per-test extras (objects, libraries) live in tests/tests.mk:
#   TEST_DEPS_test_foo := build-relative archives or objects
#   TEST_LIBS_test_foo := -lglpk
-include tests/tests.mk

$(BUILD)/tests/support/%.o: tests/support/%.c Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(YAML_CFLAGS) $(CMOCKA_CFLAGS) $(LCM_INC) -Icore/src -Itests -c $< -o $@

$(BUILD)/tests/%.o: tests/%.c Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(YAML_CFLAGS) $(CMOCKA_CFLAGS) $(LCM_INC) -Icore/src -Itests -c $< -o $@

.SECONDEXPANSION:
$(BUILD)/tests/test_%: $(BUILD)/tests/test_%.o $(TEST_SUPPORT_OBJS) $$(TEST_DEPS_test_$$*) $(CORE_LIB)
	$(CXX) $(LDFLAGS_ALL) -rdynamic -o $@ $< $(TEST_SUPPORT_OBJS) $(TEST_DEPS_test_$*) $(CORE_LIB) \
	    $(TEST_LIBS_test_$*) $(CMOCKA_LIBS) $(CORE_LIBS)

tests-build: all $(FIXTURES) $(TESTS) $(BUILD)/tools/study_plot
plugins: $(PLUGINS)
fixtures: $(FIXTURES)

# ---- what users type ----------------------------------------------------------

run: deps-run
	$(MAKE) all
	./amplan -r $(DEFAULT_ROBOT) -t $(DEFAULT_TASK)

# Tests run on a separate sanitizer build (build/san) so ./amplan stays fast.
# tests/run_tests.sh keeps the runs they start off this host's LCM multicast.
test: deps
	$(MAKE) BUILD=build/san SAN=1 tests-build
	$(MAKE) all
	AM_BUILD=build/san tests/run_tests.sh build/san/tests

check: test

# Benchmarks are release builds; they print figures and assert nothing.
BENCH_SRCS := $(wildcard tests/bench/bench_*.c)
BENCHES := $(BENCH_SRCS:tests/bench/%.c=$(BUILD)/tests/bench/%)

$(BUILD)/tests/bench/bench_libra: $(BUILD)/tests/bench/bench_libra.o $(BUILD)/tests/bench/sim_count.o $(BUILD)/robots/libra/liblibra.a $(CORE_LIB)
	$(CC) $(LDFLAGS_ALL) -rdynamic -o $@ $^ $(CORE_LIBS)

$(BUILD)/tests/bench/bench_search: $(BUILD)/tests/bench/bench_search.o $(CORE_LIB)
	$(CC) $(LDFLAGS_ALL) -rdynamic -o $@ $^ $(CORE_LIBS)

$(BUILD)/tests/bench/bench_dynamic: $(BUILD)/tests/bench/bench_dynamic.o $(BUILD)/tests/bench/sim_count.o $(CORE_LIB)
	$(CC) $(LDFLAGS_ALL) -rdynamic -o $@ $^ $(CORE_LIBS)

# tests/bench/bench.sh runs them and ./amplan (README, "Performance"): the
# table on stdout, the figures in $(BUILD)/bench/bench.json and bench.md.
bench: deps-run
	$(MAKE) all $(BENCHES)
	tests/bench/bench.sh $(BUILD) $(BUILD)/bench
	tests/bench/planners.sh $(BUILD) $(BUILD)/bench
	tests/bench/simplify.sh $(BUILD) $(BUILD)/bench
	tests/bench/ga.sh $(BUILD) $(BUILD)/bench

# The paper's findings (README, "The paper's findings"): a few minutes.
paper: deps-run
	$(MAKE) all
	tests/paper/paper.sh $(BUILD)/amplan results

# The geometry study (robots/libra/README.md, "The geometry study"): STUDY_N
# sampled LIBRA geometries, every paper question asked of each by the complete
# / informed searches as one sweep; tables, plots and the OMPL database under
# STUDY_OUT. 12 minutes at load 5-8 on 2 shared cores (0.9 CPU s a sample);
# STUDY_N=4 for a quick look.
STUDY_N ?= 512
STUDY_OUT ?= results/geometry_study
$(BUILD)/tools/study_plot: tools/geometry_study/study_plot.c core/src/report_plot.h $(CORE_LIB) Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Icore/src -o $@ $< $(CORE_LIB) $(LDFLAGS_ALL) $(CORE_LIBS)

geometry-study: deps-run
	$(MAKE) all $(BUILD)/tools/study_plot
	tools/geometry_study/study.sh $(BUILD) $(STUDY_OUT) $(STUDY_N)

# The learned-module experiment (README, "Learned modules"): minutes, not a test.
bench-learned: deps-run
	$(MAKE) all
	tests/bench/learned_modules.sh $(BUILD)/amplan

# lcm-spy with amplan's types: Java classes from lcm-gen -j in a jar on
# CLASSPATH. /usr/bin/lcm-spy passes -Xincgc, which Java 17 refuses unless
# told to ignore it. SPY_ARGS go to lcm-spy (e.g. SPY_ARGS='-l udpm://...').
SPY_DIR := $(BUILD)/spy
SPY_JAR := $(SPY_DIR)/amplan_lcmtypes.jar
LCM_JAR := /usr/share/java/lcm.jar

$(SPY_JAR): $(LCM_TYPES)
	rm -rf $(SPY_DIR)/java $(SPY_DIR)/classes
	mkdir -p $(SPY_DIR)/java $(SPY_DIR)/classes
	lcm-gen -j --jpath $(SPY_DIR)/java $(LCM_TYPES)
	javac -nowarn -cp $(LCM_JAR) -d $(SPY_DIR)/classes $(SPY_DIR)/java/amplan/*.java
	jar cf $@ -C $(SPY_DIR)/classes .

# lcm-spy is a window: without a display it would die with a Java stack
# trace, so say what to do instead.
spy: deps-spy
	@if [ -z "$$DISPLAY" ]; then \
	    echo "amplan: make spy: no display (DISPLAY is not set), and lcm-spy is a window."; \
	    echo "  Run it where there is one (a desktop, ssh -X), or headless under Xvfb:"; \
	    echo "    xvfb-run -a -s '-screen 0 1280x800x24' make spy"; \
	    echo "  and take a screenshot of that display with ImageMagick's import -window root."; \
	    exit 1; fi
	$(MAKE) $(SPY_JAR)
	CLASSPATH=$(ROOT)/$(SPY_JAR) JAVA_TOOL_OPTIONS=-XX:+IgnoreUnrecognizedVMOptions lcm-spy $(SPY_ARGS)

# ---- fuzzing (tests/fuzz/README.md) -------------------------------------------
# clang's libFuzzer with ASan+UBSan: the harnesses and the core (and the LIBRA
# task reader) they drive are built with coverage under $(FUZZ_DIR); the
# plan harness dlopens the release plugins of $(BUILD).
FUZZ_CC ?= clang
FUZZ_TIME ?= 60
FUZZ_DIR := $(BUILD)/fuzz
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_CFLAGS = -std=c17 -O1 -g $(WARN) $(FUZZ_SAN) -Icore/include -Icore/src -Iplugins/shared $(DEFS) \
              $(YAML_CFLAGS) $(LCM_INC)
FUZZ_HARNESSES := $(patsubst tests/fuzz/%.c,%,$(wildcard tests/fuzz/fuzz_*.c))
FUZZ_BINS := $(FUZZ_HARNESSES:%=$(FUZZ_DIR)/%)
FUZZ_LIB_SRCS := $(CORE_SRCS) robots/libra/libra_task.c \
                 $(wildcard plugins/planner_ga/*.c)
FUZZ_LIB_OBJS := $(FUZZ_LIB_SRCS:%.c=$(FUZZ_DIR)/%.o)

$(FUZZ_DIR)/%.o: %.c Makefile | $(LCM_GEN_H)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $< -o $@

$(FUZZ_DIR)/libfuzzcore.a: $(FUZZ_LIB_OBJS) $(LCM_GEN_OBJS)
	rm -f $@ && ar rcs $@ $^

$(FUZZ_DIR)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_DIR)/libfuzzcore.a Makefile
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer -rdynamic -o $@ $< $(FUZZ_DIR)/libfuzzcore.a \
	    $(CORE_LIBS)

fuzz-build: $(FUZZ_BINS)

fuzz: deps-fuzz
	$(MAKE) all fuzz-build
	tests/fuzz/run_fuzz.sh $(FUZZ_DIR) $(FUZZ_TIME) $(FUZZ_HARNESSES)

# ---- mutations (tests/mutations.txt) -------------------------------------------
# Not part of make test: each mutation rebuilds part of the sanitizer build of
# a scratch copy and runs its tests (README, "Tests"). ONLY=name runs one.
mutate: deps
	tests/mutate.sh tests/mutations.txt

# ---- valgrind -------------------------------------------------------------------
# The end-to-end runs (tests/valgrind_runs.sh) on the release build.
test-valgrind: deps-valgrind
	$(MAKE) all
	tests/valgrind_runs.sh $(BUILD)/amplan

# Installs the command, the plugins, the public headers (the plugin SDK),
# the LCM types and amplan.pc, so a plugin outside the tree builds with
#   cc -shared -fPIC $(pkg-config --cflags amplan) myrobot.c -o myrobot.so
# DESTDIR stages the whole tree (packaging); PREFIX is where it will run.
# The installed amplan finds its plugins in $(plugindir) and its robot models
# and example tasks under $(datadir)/amplan, so it needs nothing of this tree.
LCM_INSTALL_DIR := $(DATA_INSTALL_DIR)/lcm
PC_INSTALL_DIR := $(pkgconfigdir)
HEADERS := $(wildcard core/include/amplan/*.h)
# The plugin SDK's header-only helpers (static inline: they link nothing).
SDK_HEADERS := $(wildcard core/include/amplan/sdk/*.h)
MODEL_FILES := $(wildcard robots/*/*.yaml robots/*/models/*.yaml)
TASK_FILES := $(wildcard tasks/*.yaml tasks/reconstruction/*.yaml) tasks/README.md
EXAMPLE_FILES := examples/cart/cart.c examples/cart/cart.yaml
# amplan.pc names its folders relative to ${prefix} where they lie under it.
pc_dir = $(patsubst $(PREFIX)/%,$${prefix}/%,$(1))
# The conformance suite, as a program a plugin author runs on one plugin
# (amplan-conformance PLUGIN.so TASK.yaml); it needs cmocka, so install
# builds it only where cmocka is installed.
HAVE_CMOCKA = $(shell pkg-config --exists cmocka && echo 1)
$(BUILD)/amplan-conformance: $(BUILD)/tests/test_conformance
	cp $< $@
install: all
	@if [ "$(HAVE_CMOCKA)" = 1 ]; then $(MAKE) --no-print-directory $(BUILD)/amplan-conformance; \
	else echo "amplan: make install: cmocka is not installed, so amplan-conformance is not (make deps-test)"; fi
	install -d $(DESTDIR)$(bindir) $(DESTDIR)$(PLUGIN_INSTALL_DIR) $(DESTDIR)$(includedir)/amplan/sdk \
	    $(DESTDIR)$(LCM_INSTALL_DIR) $(DESTDIR)$(PC_INSTALL_DIR) $(DESTDIR)$(DATA_INSTALL_DIR)/tasks \
	    $(DESTDIR)$(DATA_INSTALL_DIR)/examples/cart
	install -m 755 $(BUILD)/amplan $(DESTDIR)$(bindir)/amplan
	$(if $(AMPLAN_MPI),install -m 755 $(AMPLAN_MPI) $(DESTDIR)$(bindir)/amplan-mpi)
	if [ -f $(BUILD)/amplan-conformance ]; then \
	    install -m 755 $(BUILD)/amplan-conformance $(DESTDIR)$(bindir)/amplan-conformance; fi
	install -m 644 $(HEADERS) $(DESTDIR)$(includedir)/amplan/
	install -m 644 $(SDK_HEADERS) $(DESTDIR)$(includedir)/amplan/sdk/
	for so in $(PLUGINS); do install -m 755 $$so $(DESTDIR)$(PLUGIN_INSTALL_DIR)/; done
	install -m 644 $(LCM_TYPES) $(DESTDIR)$(LCM_INSTALL_DIR)/
	for f in $(MODEL_FILES) $(TASK_FILES); do install -d $(DESTDIR)$(DATA_INSTALL_DIR)/$$(dirname $$f) && \
	    install -m 644 $$f $(DESTDIR)$(DATA_INSTALL_DIR)/$$f || exit 1; done
	install -m 644 $(EXAMPLE_FILES) $(DESTDIR)$(DATA_INSTALL_DIR)/examples/cart/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@PLUGIN_DIR@|$(call pc_dir,$(PLUGIN_INSTALL_DIR))|' \
	    -e 's|@INCLUDE_DIR@|$(call pc_dir,$(includedir))|' \
	    -e 's|@LCM_DIR@|$(call pc_dir,$(LCM_INSTALL_DIR))|' \
	    -e 's|@VERSION@|$(VERSION)|' core/amplan.pc.in > $(DESTDIR)$(PC_INSTALL_DIR)/amplan.pc
	chmod 644 $(DESTDIR)$(PC_INSTALL_DIR)/amplan.pc

# Removes exactly what install put there, then the folders it made if empty.
uninstall:
	rm -f $(DESTDIR)$(bindir)/amplan $(DESTDIR)$(bindir)/amplan-conformance $(DESTDIR)$(bindir)/amplan-mpi \
	    $(DESTDIR)$(PC_INSTALL_DIR)/amplan.pc
	rm -f $(HEADERS:core/include/amplan/%=$(DESTDIR)$(includedir)/amplan/%)
	rm -f $(SDK_HEADERS:core/include/amplan/%=$(DESTDIR)$(includedir)/amplan/%)
	rm -f $(foreach so,$(PLUGINS),$(DESTDIR)$(PLUGIN_INSTALL_DIR)/$(notdir $(so)))
	rm -f $(LCM_TYPES:core/lcm/%=$(DESTDIR)$(LCM_INSTALL_DIR)/%)
	rm -f $(MODEL_FILES:%=$(DESTDIR)$(DATA_INSTALL_DIR)/%)
	rm -f $(TASK_FILES:%=$(DESTDIR)$(DATA_INSTALL_DIR)/%)
	rm -f $(EXAMPLE_FILES:examples/%=$(DESTDIR)$(DATA_INSTALL_DIR)/examples/%)
	-rmdir $(DESTDIR)$(includedir)/amplan/sdk $(DESTDIR)$(includedir)/amplan $(DESTDIR)$(PLUGIN_INSTALL_DIR) $(DESTDIR)$(libdir)/amplan \
	    $(DESTDIR)$(LCM_INSTALL_DIR) $(DESTDIR)$(DATA_INSTALL_DIR)/tasks/reconstruction $(DESTDIR)$(DATA_INSTALL_DIR)/tasks \
	    $(DESTDIR)$(DATA_INSTALL_DIR)/examples/cart $(DESTDIR)$(DATA_INSTALL_DIR)/examples \
	    $(sort $(dir $(MODEL_FILES:%=$(DESTDIR)$(DATA_INSTALL_DIR)/%))) \
	    $(DESTDIR)$(DATA_INSTALL_DIR)/robots $(DESTDIR)$(DATA_INSTALL_DIR) 2>/dev/null

clean:
	rm -rf build amplan

# ---- Debian packages ----------------------------------------------------------
# Install what is missing with apt-get when root; otherwise print the exact
# command and stop.
define INSTALL_PKGS
@missing=""; for p in $(1); do \
    dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
done; \
if [ -n "$$missing" ]; then \
    if [ "$$(id -u)" = 0 ]; then \
        echo "amplan: installing$$missing"; \
        apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
    else \
        echo "amplan: missing Debian packages; run:"; \
        echo "  sudo apt-get install -y$$missing"; \
        exit 1; \
    fi; \
fi
endef

deps-run:
	$(call INSTALL_PKGS,$(PKGS_RUN))

deps-test: deps-run
	$(call INSTALL_PKGS,$(PKGS_TEST))

deps: deps-run deps-test

deps-spy: deps-run
	$(call INSTALL_PKGS,$(PKGS_SPY))

deps-fuzz: deps-run
	$(call INSTALL_PKGS,$(PKGS_FUZZ))

deps-valgrind: deps-run
	$(call INSTALL_PKGS,$(PKGS_VALGRIND))

deps-mpi: deps-run
	$(call INSTALL_PKGS,$(PKGS_MPI))

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
