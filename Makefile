# omnileap: the one build.
#
#   make              build every library, tool and test binary into build/
#   make test         build and run every test; last line "N passed, N failed"
#   make bench        run the benchmarks (medians, p99, max, callgrind counts)
#   make run          the main job (eight-direction jump sequence on the model)
#   make fuzz         long libFuzzer runs (ASan+UBSan)
#   make clean      (make distclean: also the downloads in ~/.cache/omnileap)
#   make CONFIG=<name>  choose a robot configuration from linker-free-config/
#
# Layout of the build tree (CONFIG is part of every object path, so two
# configurations never share an object):
#   build/obj/<CONFIG>/<mode>/<source>.o    mode = release (tools, bench) or
#                                           check (tests: asserts and Eigen's
#                                           runtime heap guard live)
#   build/obj/<CONFIG>/<mode>/lib/lib<module>.a
#   build/bin/<tool>                        tools of the last CONFIG built
#   build/test/<CONFIG>/<group>             gtest binaries
#   build/bench/                            benchmark binaries and results
#
# A "module" is one directory with .cpp files under control/, drivers/,
# hil/, firmware/ or platform/; it becomes one static library. Tools
# (tools/<name>/) and test groups (tests/unit/<group>/, tests/bench/<name>/)
# list the modules they link in a file named LIBS, so one broken module does
# not stop the others from building.

SHELL := /bin/bash
.DEFAULT_GOAL := all
# Build on every core unless a -j was given (CI calls plain "make test").
ifeq ($(filter -j%,$(MAKEFLAGS)),)
MAKEFLAGS += -j$(shell nproc)
endif

CONFIG ?= mini_cheetah
CONFIG_DIR := linker-free-config/$(CONFIG)
ifeq ($(wildcard $(CONFIG_DIR)/omnileap_config.hpp),)
$(error CONFIG=$(CONFIG): no $(CONFIG_DIR)/omnileap_config.hpp; available: $(notdir $(patsubst %/omnileap_config.hpp,%,$(wildcard linker-free-config/*/omnileap_config.hpp))))
endif
-include $(CONFIG_DIR)/config.mk

# V=1 shows the full command lines.
Q := $(if $(V),,@)

B := build
OBJROOT := $(B)/obj/$(CONFIG)
BIN := $(B)/bin
TESTBIN := $(B)/test/$(CONFIG)
BENCHBIN := $(B)/bench/bin

CXX ?= g++
ifeq ($(CXX),c++)
CXX := g++
endif
CXXSTD := -std=c++17
EIGEN_INC := /usr/include/eigen3
# Target CPU flags come from the config (config.mk); -march=native by default.
MARCH ?= -march=native

COMMON_FLAGS := $(CXXSTD) -isystem $(EIGEN_INC) -I. -Ilinker-free-config -I$(CONFIG_DIR) \
  -DEIGEN_RUNTIME_NO_MALLOC -MMD -MP -pipe
# The no-heap folders: no exceptions, no RTTI, every warning an error.
STRICT_FLAGS := -fno-exceptions -fno-rtti -fno-threadsafe-statics \
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Werror
# Tools and tests may allocate and throw (gtest does); warnings still errors.
LOOSE_FLAGS := -Wall -Wextra -Wshadow -Werror
RELEASE_FLAGS := -O3 $(MARCH) -DNDEBUG -g
CHECK_FLAGS := -O1 $(MARCH) -g -fno-omit-frame-pointer
# Instruction counts (valgrind --tool=callgrind) come from a separate build:
# valgrind 3.19 cannot decode AVX-512, which -march=native emits on this
# machine, and the peers' counts quoted in the issues were taken at
# -O2 -march=x86-64-v3.
CALLGRIND_FLAGS := -O2 -march=x86-64-v3 -DNDEBUG -g
STRICT_DIRS := control/% drivers/% hil/% firmware/% platform/%

flags_for = $(COMMON_FLAGS) \
  $(if $(filter $(STRICT_DIRS),$(1)),$(STRICT_FLAGS),$(LOOSE_FLAGS)) \
  $(if $(findstring /check/,$(2)),$(CHECK_FLAGS),$(if $(findstring /callgrind/,$(2)),$(CALLGRIND_FLAGS),$(RELEASE_FLAGS)))

LDLIBS_COMMON := -lpthread -lutil

# ---------------------------------------------------------------- deps ----
# Checks the Debian packages the build needs; installs them when root,
# otherwise stops with the exact command.
DEPS_STAMP := $(B)/.deps-ok
$(DEPS_STAMP): tools/install-deps.sh
	@bash tools/install-deps.sh
	@mkdir -p $(B) && touch $@
deps: $(DEPS_STAMP)

# -------------------------------------------------------------- modules ---
MODULE_SRCS := $(wildcard control/*/*.cpp drivers/*/*.cpp hil/*/*.cpp firmware/*/*.cpp platform/*/*.cpp firmware/*.cpp platform/*.cpp)
MODULES := $(sort $(patsubst %/,%,$(dir $(MODULE_SRCS))))
lib_name = $(subst /,_,$(1))
lib_path = $(OBJROOT)/$(2)/lib/lib$(call lib_name,$(1)).a
module_objs = $(patsubst %.cpp,$(OBJROOT)/$(2)/%.o,$(wildcard $(1)/*.cpp))

define MODULE_RULES
$(call lib_path,$(1),$(2)): $(call module_objs,$(1),$(2))
	@mkdir -p $$(@D)
	@rm -f $$@
	$(Q)ar rcs $$@ $$^
endef
$(foreach m,$(MODULES),$(foreach x,release check callgrind,$(eval $(call MODULE_RULES,$(m),$(x)))))

# libs a tool/test dir links: the modules named in its LIBS file that have
# sources (header-only modules need no library).
libs_of = $(foreach m,$(filter $(MODULES),$(shell cat $(1)/LIBS 2>/dev/null)),$(call lib_path,$(m),$(2)))

# ------------------------------------------------------------- compile ----
# Progress "[k/N] CXX file": N = the compiles a dry run of the same goals
# lists (counted once, by the top-level make; not for clean/-n/V=1), k counts
# the compiles as they start (one line per compile in PROGRESS_FILE, under
# flock so parallel jobs get distinct numbers).
PROGRESS_FILE := $(B)/.progress
ifeq ($(MAKELEVEL)$(V)$(findstring n,$(firstword -$(MAKEFLAGS))),0)
ifneq ($(filter-out clean distclean deps,$(or $(MAKECMDGOALS),all)),)
# (The command line's variables go along: $(shell) does not pass them on.)
PROGRESS_TOTAL := $(shell mkdir -p $(B) && : > $(PROGRESS_FILE) && $(MAKE) -n --no-print-directory $(MAKEOVERRIDES) $(MAKECMDGOALS) 2>/dev/null | grep -c '^echo "  CXX ')
endif
endif
cxx_note = $(if $(filter-out 0,$(PROGRESS_TOTAL)),echo "[$$(flock $(PROGRESS_FILE) sh -c 'echo >> $(PROGRESS_FILE); wc -l < $(PROGRESS_FILE)')/$(PROGRESS_TOTAL)] CXX  $(1)",echo "  CXX  $(1)")
$(OBJROOT)/release/%.o: %.cpp | $(DEPS_STAMP)
	@mkdir -p $(@D)
	@$(if $(Q),$(call cxx_note,$< [$(CONFIG) release]))
	$(Q)$(CXX) $(call flags_for,$<,$@) -c $< -o $@
$(OBJROOT)/check/%.o: %.cpp | $(DEPS_STAMP)
	@mkdir -p $(@D)
	@$(if $(Q),$(call cxx_note,$< [$(CONFIG) check]))
	$(Q)$(CXX) $(call flags_for,$<,$@) -c $< -o $@
$(OBJROOT)/callgrind/%.o: %.cpp | $(DEPS_STAMP)
	@mkdir -p $(@D)
	@$(if $(Q),$(call cxx_note,$< [$(CONFIG) callgrind]))
	$(Q)$(CXX) $(call flags_for,$<,$@) -c $< -o $@

# Binaries of build/bin belong to one CONFIG at a time: relink when it changes.
CONFIG_STAMP := $(BIN)/.config
$(CONFIG_STAMP): FORCE
	@mkdir -p $(@D)
	@echo $(CONFIG) | cmp -s - $@ || echo $(CONFIG) > $@
FORCE:

# ----------------------------------------------------- C library ----------
# build/lib/libomnileap.a: every control/ module (release) behind the C
# interface control/capi/omnileap_c.h, for other simulators and bridges.
CONTROL_MODULES := $(filter control/%,$(MODULES))
OMNILEAP_LIB := $(B)/lib/libomnileap.a
$(OMNILEAP_LIB): $(foreach m,$(CONTROL_MODULES),$(call module_objs,$(m),release)) $(CONFIG_STAMP)
	@mkdir -p $(@D)
	@rm -f $@
	@$(if $(Q),echo "  AR   $@")
	$(Q)ar rcs $@ $(filter %.o,$^)
lib: $(OMNILEAP_LIB)

# --------------------------------------------------------------- tools ----
# tools/<name>/ -> build/bin/<name> (release). make test builds the same tools
# from the check objects into build/test/<CONFIG>/bin/ (the shell tests use
# those, through $OMNILEAP_BIN), so a test run compiles every source once.
# A LIBS file may name "libomnileap": the C library of the same mode.
TOOL_DIRS := $(patsubst %/,%,$(sort $(dir $(wildcard tools/*/*.cpp))))
TOOLS := $(foreach d,$(TOOL_DIRS),$(BIN)/$(notdir $(d)))
TEST_TOOLS := $(foreach d,$(TOOL_DIRS),$(TESTBIN)/bin/$(notdir $(d)))
CHECK_OMNILEAP_LIB := $(TESTBIN)/lib/libomnileap.a
$(CHECK_OMNILEAP_LIB): $(foreach m,$(CONTROL_MODULES),$(call module_objs,$(m),check))
	@mkdir -p $(@D)
	@rm -f $@
	$(Q)ar rcs $@ $(filter %.o,$^)
omnileap_lib_of = $(if $(filter libomnileap,$(shell cat $(1)/LIBS 2>/dev/null)),$(if $(filter check,$(2)),$(CHECK_OMNILEAP_LIB),$(OMNILEAP_LIB)))
# $(1) tool dir, $(2) mode, $(3) output dir, $(4) link flags
define TOOL_RULES
$(3)/$(notdir $(1)): $(patsubst %.cpp,$(OBJROOT)/$(2)/%.o,$(wildcard $(1)/*.cpp)) $(call libs_of,$(1),$(2)) $(call omnileap_lib_of,$(1),$(2)) $(CONFIG_STAMP)
	@mkdir -p $$(@D)
	@$(if $(Q),echo "  LD   $$@")
	$(Q)$(CXX) $(4) -o $$@ $$(filter %.o,$$^) -Wl,--start-group $$(filter %.a,$$^) -Wl,--end-group $(LDLIBS_COMMON) $$(if $$(filter release,$(2)),$$(TOOL_LDLIBS_$(notdir $(1))))
endef
$(foreach d,$(TOOL_DIRS),$(eval $(call TOOL_RULES,$(d),release,$(BIN),$(RELEASE_FLAGS))))
$(foreach d,$(TOOL_DIRS),$(eval $(call TOOL_RULES,$(d),check,$(TESTBIN)/bin,$(CHECK_FLAGS))))

# --------------------------------------------------------------- tests ----
# tests/unit/<group>/*.cpp -> one gtest binary per group (check mode).
# A group that defines main() itself lists "own-main" in its LIBS file.
GTEST_LIBS := -lgtest -lpthread
TEST_DIRS := $(patsubst %/,%,$(sort $(dir $(wildcard tests/unit/*/*.cpp))))
TESTS := $(foreach d,$(TEST_DIRS),$(TESTBIN)/$(notdir $(d)))
define TEST_RULES
$(TESTBIN)/$(notdir $(1)): $(patsubst %.cpp,$(OBJROOT)/check/%.o,$(wildcard $(1)/*.cpp)) $(call libs_of,$(1),check)
	@mkdir -p $$(@D)
	@$(if $(Q),echo "  LD   $$@")
	$(Q)$(CXX) $(CHECK_FLAGS) -o $$@ $$(filter %.o,$$^) -Wl,--start-group $$(filter %.a,$$^) -Wl,--end-group \
	  $$(if $$(filter own-main,$$(shell cat $(1)/LIBS 2>/dev/null)),-lgtest,-lgtest_main -lgtest) $(LDLIBS_COMMON)
endef
$(foreach d,$(TEST_DIRS),$(eval $(call TEST_RULES,$(d))))

# tests/bench/<name>/*.cpp -> one benchmark binary each (release mode).
BENCH_DIRS := $(patsubst %/,%,$(sort $(dir $(wildcard tests/bench/*/*.cpp))))
BENCHES := $(foreach d,$(BENCH_DIRS),$(BENCHBIN)/$(notdir $(d)))
CALLGRIND_BENCHES := $(foreach d,$(BENCH_DIRS),$(B)/bench/callgrind-bin/$(notdir $(d)))
define BENCH_RULES
$(BENCHBIN)/$(notdir $(1)): $(patsubst %.cpp,$(OBJROOT)/release/%.o,$(wildcard $(1)/*.cpp)) $(call libs_of,$(1),release)
	@mkdir -p $$(@D)
	@$(if $(Q),echo "  LD   $$@")
	$(Q)$(CXX) $(RELEASE_FLAGS) -o $$@ $$(filter %.o,$$^) -Wl,--start-group $$(filter %.a,$$^) -Wl,--end-group $(LDLIBS_COMMON)
endef
$(foreach d,$(BENCH_DIRS),$(eval $(call BENCH_RULES,$(d))))
define CALLGRIND_BENCH_RULES
$(B)/bench/callgrind-bin/$(notdir $(1)): $(patsubst %.cpp,$(OBJROOT)/callgrind/%.o,$(wildcard $(1)/*.cpp)) $(call libs_of,$(1),callgrind)
	@mkdir -p $$(@D)
	@$(if $(Q),echo "  LD   $$@")
	$(Q)$(CXX) $(CALLGRIND_FLAGS) -o $$@ $$(filter %.o,$$^) -Wl,--start-group $$(filter %.a,$$^) -Wl,--end-group $(LDLIBS_COMMON)
endef
$(foreach d,$(BENCH_DIRS),$(eval $(call CALLGRIND_BENCH_RULES,$(d))))

# Extra rules that belong to one part of the tree (fuzz targets, plots, ...).
-include $(wildcard tests/*/rules.mk tools/*/rules.mk hil/*/rules.mk)

# -------------------------------------------------------------- targets ---
# The second configuration that "make test" builds and runs, to prove the code
# is parameterised by the config and not by constants.
SECOND_CONFIG := mini_cheetah_24nm

all: $(OMNILEAP_LIB) $(TOOLS) $(TESTS) $(BENCHES)

tools: $(TOOLS)
tests-build: $(TESTS) $(TEST_TOOLS) $(TEST_EXTRA_DEPS)

test: tests-build
	@$(MAKE) --no-print-directory CONFIG=$(SECOND_CONFIG) second-config-tests
	@bash tests/run_tests.sh --config $(CONFIG) --second $(SECOND_CONFIG)

# Only the groups that check the configuration itself run under the second config.
SECOND_CONFIG_GROUPS := config kinematics
second-config-tests: $(filter $(addprefix $(TESTBIN)/,$(SECOND_CONFIG_GROUPS)),$(TESTS))

bench: $(BENCHES) $(CALLGRIND_BENCHES) $(TOOLS) $(BENCH_EXTRA_DEPS)
	@bash tests/bench/run_bench.sh

# The main job needs one tool: build that first (make tools builds the rest).
run: $(BIN)/omnileap-sim
	@bash tools/run-main-job.sh

clean:
	rm -rf $(B)

# Downloads kept outside build/ so make clean keeps them (the VM scripts'
# Debian RT kernel, tests/vm/vm_lib.sh); distclean removes them too.
OMNILEAP_CACHE := $(or $(XDG_CACHE_HOME),$(HOME)/.cache)/omnileap
distclean: clean
	rm -rf $(OMNILEAP_CACHE)

.PHONY: all lib tools tests-build test second-config-tests bench run clean distclean deps fuzz FORCE

DEPFILES := $(shell find $(B)/obj -name '*.d' 2>/dev/null)
-include $(DEPFILES)
