# omnileap: the one build.
#
#   make              build every library, tool and test binary into build/
#   make test         build and run every test; last line "N passed, N failed"
#   make bench        run the benchmarks (medians, p99, max, callgrind counts)
#   make run          the main job (eight-direction jump sequence on the model)
#   make robot        the robot binary for the config's robot computer (static, stripped)
#   make image        the robot image: build/image/{vmlinuz,initramfs.cpio.gz,manifest.txt}
#   make image-boot   boot it in QEMU on vcan with the built-in robot: start-up, stand, one jump
#   make fuzz         long libFuzzer runs (ASan+UBSan); make fuzz-long: 10^7 executions
#   make soak         one simulated hour of random jumps and faults (tools/fw-soak)
#   make goldens      re-record the golden replay logs (tests/data/replay/README.md: when)
#   make clean        remove build/ but its download cache;  make distclean: all of build/
#   make CONFIG=<name>  choose a robot configuration from linker-free-config/
#   V=1               show the full command lines
#   make SANITIZE=1 test  the same tests under ASan + UBSan (own build folders)
#
# Two kinds of CPU target, never the build machine's own ("native"):
#   HOST_MARCH   everything that runs on the build machine (tests, tools,
#                benchmarks): a fixed baseline, -march=x86-64-v3 (AVX2, FMA)
#                by default, -march=x86-64-v2 on a CPU without AVX2/FMA.
#   ROBOT_MARCH  the robot binary only: named by the config's config.mk
#                (ROBOT_CPU, ROBOT_MARCH), e.g. the paper's i3-8145U NUC.
#
# Layout of the build tree. Every object path holds the config and the CPU
# target, so a different config or target never reuses an object:
#   build/obj/<CONFIG>/<target>/<mode>/<source>.o   mode: release (tools,
#          bench), check (tests: asserts and Eigen's heap guard live),
#          callgrind (instruction counts), robot (the robot binary)
#   build/obj/<CONFIG>/<target>/<mode>/lib/lib<module>.a
#   build/pch/<target>/<kind>/        the check mode's precompiled headers
#   build/bin/<tool>                  tools of the last CONFIG/HOST_MARCH built
#   build/test/<CONFIG>/<group>       gtest binaries; build/test/<CONFIG>/bin/ the
#                                     tools built from the check objects
#   build/bench/                      benchmark binaries and results
#   build/robot/<CONFIG>/<ROBOT_CPU>/omnileap-fw   the robot binary
#
# Modules and programs. A module is one folder with sources under control/,
# drivers/, hil/, firmware/ or platform/ (one static library), or a header-only
# helper folder (tests/counting_allocator, tests/bench/harness). A program is
# a tool (tools/<name>/), a test group (tests/unit/<group>/), a benchmark
# (tests/bench/<name>/) or the robot binary (firmware/main/). Each module and
# program lists the modules it uses DIRECTLY in a file named DEPS (one folder
# per line, nothing else); the build links the closure. `make test` checks
# every DEPS file against the folder's #include lines
# (tools/build/module_deps.py --check; --write regenerates them).

SHELL := /bin/bash
.DEFAULT_GOAL := all
# Build on every core unless a -j was given (CI calls plain "make test");
# a sub-make shares its parent's jobs.
ifeq ($(MAKELEVEL)$(filter -j%,$(MAKEFLAGS)),0)
MAKEFLAGS += -j$(shell nproc)
endif

CONFIG ?= mini_cheetah
CONFIG_DIR := linker-free-config/$(CONFIG)
ifeq ($(wildcard $(CONFIG_DIR)/omnileap_config.hpp),)
$(error CONFIG=$(CONFIG): no $(CONFIG_DIR)/omnileap_config.hpp; available: $(notdir $(patsubst %/omnileap_config.hpp,%,$(wildcard linker-free-config/*/omnileap_config.hpp))))
endif
include $(CONFIG_DIR)/config.mk
ifeq ($(strip $(ROBOT_CPU)),)
$(error $(CONFIG_DIR)/config.mk must name the robot computer: ROBOT_CPU and ROBOT_MARCH)
endif
ifneq ($(filter %=native,$(ROBOT_MARCH)),)
$(error ROBOT_MARCH=$(ROBOT_MARCH): name the robot's CPU (e.g. -march=skylake), not the build machine's)
endif

# V=1 shows the full command lines.
Q := $(if $(V),,@)
empty :=
space := $(empty) $(empty)

CXX ?= g++
ifeq ($(CXX),c++)
CXX := g++
endif
CXXSTD := -std=c++17
EIGEN_INC := /usr/include/eigen3

# ------------------------------------------------------------ CPU targets --
ifneq ($(MARCH),)
$(warning MARCH is not used any more: HOST_MARCH=$(MARCH) for host builds, ROBOT_MARCH/ROBOT_CPU in config.mk for the robot binary)
HOST_MARCH := $(MARCH)
endif
HOST_HAS_V3 := $(shell grep -qw avx2 /proc/cpuinfo && grep -qw fma /proc/cpuinfo && grep -qw bmi2 /proc/cpuinfo && echo yes)
HOST_MARCH ?= $(if $(HOST_HAS_V3),-march=x86-64-v3,-march=x86-64-v2)
ifneq ($(filter %=native,$(HOST_MARCH)),)
$(error HOST_MARCH=$(HOST_MARCH): host builds use a fixed baseline so that results do not depend on the build machine)
endif
# valgrind 3.19 decodes up to AVX2, and the instruction counts compare across
# machines only at one fixed target.
CALLGRIND_MARCH := -march=x86-64-v3
# A folder name for a set of target flags: "-march=x86-64-v3" -> "x86-64-v3".
target_key = $(subst $(space),_,$(subst =,-,$(patsubst -march=%,%,$(strip $(1)))))
HOST_KEY := $(call target_key,$(HOST_MARCH))
ROBOT_KEY := $(call target_key,$(ROBOT_MARCH))

# GCC 12's avx512fintrin.h trips -Wuninitialized on Eigen's AVX-512 code (a
# false positive in the system header, fixed in GCC 13). For an AVX-512 robot
# target only, that one header is included first with the warning off inside
# it; our own code keeps every warning an error.
target_has_avx512 = $(shell $(CXX) $(1) -dM -E -x c++ /dev/null 2>/dev/null | grep -q __AVX512F__ && echo yes)
AVX512_WORKAROUND := -include platform/compiler/gcc12_avx512_uninit.hpp
ROBOT_WORKAROUND := $(if $(call target_has_avx512,$(ROBOT_MARCH)),$(AVX512_WORKAROUND))

# SANITIZE=1: the check build (test groups and the tools the shell tests run)
# under ASan + UBSan, in folders of its own ("<target>+asan-ubsan" objects,
# build/test/<CONFIG>+asan-ubsan binaries), so it never mixes with normal
# objects. UBSan's vptr check is off everywhere: it needs the RTTI of every
# polymorphic class, and the no-heap folders are built without RTTI (with it
# on, any test that touches their classes fails to link). The null,
# nonnull-attribute and returns-nonnull-attribute checks are off too: they
# imply -fno-delete-null-pointer-checks, under which GCC 12 no longer treats
# the address of a function as a constant (fn == nullptr), so the stage
# table's static_asserts (firmware/app/stage_table.hpp) fail to compile; a
# null dereference still stops the test under ASan (SEGV report).
# -Wmaybe-uninitialized is off in this build only: the instrumentation
# changes what GCC inlines and it then flags Eigen's own aliasing temporary
# (AssignEvaluator.h "tmp", in tests/unit/dynamics); GCC's manual warns that
# sanitizers raise its false-positive rate and advises against -Werror with
# them. The normal check build keeps the warning an error on the same code.
SANITIZE ?=
ifneq ($(filter-out 0,$(SANITIZE)),)
SAN_KEY := +asan-ubsan
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize=vptr,null,nonnull-attribute,returns-nonnull-attribute \
  -fno-sanitize-recover=undefined -Wno-maybe-uninitialized
# SAN_FILE_FLAGS_<source>: sanitizer flags of one file, after SAN_FLAGS.
# The QP solver's fully unrolled factorisation at N = 18 and 24 (explicit
# instances in control/qp, the sizes of qp-solve and of the QP tests) takes
# minutes to compile under ASan + UBSan with UBSan's object-size, alignment
# and bounds checks (measured: 18x26 alone 356 s, the five sizes of qp-solve
# together never finished in 27 CPU-min), about a minute without them (it
# needs all three off). Those two files only drop them; every other UBSan
# check stays on there, and ASan still stops any out-of-bounds access at run
# time. Every other file, N <= 12 included (the firmware's VMC and WBC
# sizes), keeps the full set.
SAN_UNROLLED_QP := -fno-sanitize=object-size,alignment,bounds
SAN_FILE_FLAGS_control/qp/dense_qp_instances_n18.cpp := $(SAN_UNROLLED_QP)
SAN_FILE_FLAGS_control/qp/dense_qp_instances_n24.cpp := $(SAN_UNROLLED_QP)
endif

B := build
OBJ_release := $(B)/obj/$(CONFIG)/$(HOST_KEY)/release
OBJ_check := $(B)/obj/$(CONFIG)/$(HOST_KEY)$(SAN_KEY)/check
OBJ_callgrind := $(B)/obj/$(CONFIG)/$(call target_key,$(CALLGRIND_MARCH))/callgrind
OBJ_robot := $(B)/obj/$(CONFIG)/$(ROBOT_KEY)/robot
MODES := release check callgrind robot
BIN := $(B)/bin
TESTBIN := $(B)/test/$(CONFIG)$(SAN_KEY)
BENCHBIN := $(B)/bench/bin
CALLGRINDBIN := $(B)/bench/callgrind-bin
ROBOT_DIR := $(B)/robot/$(CONFIG)/$(ROBOT_CPU)
ROBOT_BIN := $(ROBOT_DIR)/omnileap-fw

COMMON_FLAGS := $(CXXSTD) -isystem $(EIGEN_INC) -I. -I$(CONFIG_DIR) \
  -DEIGEN_RUNTIME_NO_MALLOC -MMD -MP -pipe
# The no-heap folders: no exceptions, no RTTI, every warning an error.
STRICT_FLAGS := -fno-exceptions -fno-rtti -fno-threadsafe-statics \
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion -Werror
# Tools and tests may allocate and throw (gtest does); warnings still errors.
LOOSE_FLAGS := -Wall -Wextra -Wshadow -Werror
MODE_FLAGS_release := -O3 $(HOST_MARCH) -DNDEBUG -g
# The check build keeps asserts and -O1 (the tests' simulations run at speed)
# but carries line tables only (-g1: file:line in backtraces and gdb, no
# variable info); full -g made its compiles about a third slower.
MODE_FLAGS_check := -O1 $(HOST_MARCH) -g1 -fno-omit-frame-pointer $(SAN_FLAGS)
MODE_FLAGS_callgrind := -O2 $(CALLGRIND_MARCH) -DNDEBUG -g
MODE_FLAGS_robot := -O3 $(ROBOT_MARCH) -DNDEBUG -g $(ROBOT_WORKAROUND)
STRICT_DIRS := interface/% control/% drivers/% hil/% firmware/% platform/%

# flags_for <source> <mode>
flags_for = $(COMMON_FLAGS) $(if $(filter $(STRICT_DIRS),$(1)),$(STRICT_FLAGS),$(LOOSE_FLAGS)) $(MODE_FLAGS_$(2)) \
  $(if $(filter check,$(2)),$(SAN_FILE_FLAGS_$(1)))

LDLIBS_COMMON := -lpthread -lutil

# ---------------------------------------------------------------- deps ----
# Checks the Debian packages the build needs; installs them when root,
# otherwise stops with the exact command.
DEPS_STAMP := $(B)/.deps-ok
$(DEPS_STAMP): tools/install-deps.sh
	@bash tools/install-deps.sh
	@mkdir -p $(B) && touch $@
deps: $(DEPS_STAMP)

# ------------------------------------------------- modules and programs ---
LIB_TOPS := interface control drivers hil firmware platform
ROBOT_MAIN_DIR := firmware/main
MODULE_SRCS := $(filter-out $(ROBOT_MAIN_DIR)/%,$(wildcard $(addsuffix /*/*.cpp,$(LIB_TOPS)) $(addsuffix /*.cpp,$(LIB_TOPS))))
MODULES := $(sort $(patsubst %/,%,$(dir $(MODULE_SRCS))))
HEADER_MODULES := $(sort $(filter-out $(MODULES),$(patsubst %/,%,$(dir $(wildcard $(addsuffix /*/*.hpp,$(LIB_TOPS)) \
  $(addsuffix /*.hpp,$(LIB_TOPS)) tests/counting_allocator/*.hpp tests/bench/harness/*.hpp)))))
TOOL_DIRS := $(patsubst %/,%,$(sort $(dir $(wildcard tools/*/*.cpp))))
TEST_DIRS := $(patsubst %/,%,$(sort $(dir $(wildcard tests/unit/*/*.cpp))))
BENCH_DIRS := $(patsubst %/,%,$(sort $(dir $(wildcard tests/bench/*/*.cpp))))
HAVE_ROBOT_MAIN := $(wildcard $(ROBOT_MAIN_DIR)/*.cpp)
PROGRAM_DIRS := $(TOOL_DIRS) $(TEST_DIRS) $(BENCH_DIRS) $(if $(HAVE_ROBOT_MAIN),$(ROBOT_MAIN_DIR))
ALL_MODULES := $(sort $(MODULES) $(HEADER_MODULES))

# DEPS_<dir>: the direct dependencies a folder declares; unknown names stop
# the build with the file that names them.
$(foreach d,$(ALL_MODULES) $(PROGRAM_DIRS),$(eval DEPS_$(d) := $(strip $(file <$(d)/DEPS))))
$(foreach d,$(ALL_MODULES) $(PROGRAM_DIRS),$(foreach m,$(DEPS_$(d)),$(if $(filter $(m),$(ALL_MODULES)),,\
  $(error $(d)/DEPS names "$(m)", which is not a module (folders with sources under $(LIB_TOPS), or tests/counting_allocator, tests/bench/harness)))))
# closure <dir>: every module reachable from the folder's DEPS.
_closure = $(if $(1),$(call _closure,$(filter-out $(2) $(1),$(sort $(foreach d,$(1),$(DEPS_$(d))))),$(sort $(2) $(1))),$(2))
closure = $(call _closure,$(DEPS_$(1)),)

lib_name = $(subst /,_,$(1))
lib_path = $(OBJ_$(2))/lib/lib$(call lib_name,$(1)).a
objs_of = $(patsubst %.cpp,$(OBJ_$(2))/%.o,$(wildcard $(1)/*.cpp))
# libs_of <program dir> <mode>: the libraries of its closure (header-only
# modules have none).
libs_of = $(foreach m,$(filter $(MODULES),$(call closure,$(1))),$(call lib_path,$(m),$(2)))

define MODULE_RULES
$(call lib_path,$(1),$(2)): $(call objs_of,$(1),$(2))
	@mkdir -p $$(@D)
	@rm -f $$@
	$(Q)ar rcs $$@ $$^
endef
$(foreach m,$(MODULES),$(foreach x,$(MODES),$(eval $(call MODULE_RULES,$(m),$(x)))))

# ------------------------------------------------------------- compile ----
# Progress "[k/N] CXX file": N = the compiles a dry run of the same goals
# lists (counted once, by the top-level make; not for clean/-n/V=1), k counts
# the compiles as they start (one line per compile in PROGRESS_FILE, under
# flock so parallel jobs get distinct numbers).
PROGRESS_FILE := $(B)/.progress
ifeq ($(MAKELEVEL)$(V)$(findstring n,$(firstword -$(MAKEFLAGS))),0)
ifneq ($(filter-out clean distclean deps print-%,$(or $(MAKECMDGOALS),all)),)
# (The command line's variables go along: $(shell) does not pass them on.)
PROGRESS_TOTAL := $(shell mkdir -p $(B) && : > $(PROGRESS_FILE) && $(MAKE) -n --no-print-directory $(MAKEOVERRIDES) $(MAKECMDGOALS) 2>/dev/null | grep -c '^echo "  CXX ')
endif
endif
cxx_note = $(if $(filter-out 0,$(PROGRESS_TOTAL)),echo "[$$(flock $(PROGRESS_FILE) sh -c 'echo >> $(PROGRESS_FILE); wc -l < $(PROGRESS_FILE)')/$(PROGRESS_TOTAL)] CXX  $(1)",echo "  CXX  $(1)")
mode_key = $(if $(filter robot,$(1)),$(ROBOT_KEY),$(if $(filter callgrind,$(1)),$(call target_key,$(CALLGRIND_MARCH)),$(HOST_KEY)$(if $(filter check,$(1)),$(SAN_KEY))))
# One pattern rule per build mode (PCH_FLAGS_<mode>: see below).
define COMPILE_RULE
$(OBJ_$(1))/%.o: %.cpp | $(DEPS_STAMP) $(PCH_GCH_$(1))
	@mkdir -p $$(@D)
	@$(if $(Q),$$(call cxx_note,$$< [$(CONFIG) $(1) $(call mode_key,$(1))]))
	$(Q)$(PCH_ENV_$(1))$(CXX) $$(call flags_for,$$<,$(1)) $$(call PCH_FLAGS_$(1),$$<) -c $$< -o $$@
endef

# ------------------------------------------- check-mode precompiled headers --
# Parsing Eigen (Core, Geometry) costs ~3 s of CPU per file and gtest ~2 s
# per test file: most of a clean `make test`. The check build (only) reads
# them from precompiled headers, one per flag set GCC insists on (-fexceptions
# and -frtti must match): "strict" (the no-heap folders), "loose" (tools) and
# "test" (tests/unit, Eigen + gtest). Each is passed with -include, so every
# check-mode file sees these system headers first; the release, callgrind and
# robot builds do not, so a file that forgets an #include still fails there
# (make run / make robot). The headers hold system headers only, so one set
# serves every CONFIG (GCC does not check -I). A .gch that GCC finds stale
# for a file's flags (e.g. qp-gen's -ffp-contract=off) is skipped and the
# header next to it is read as text: slower, same result. ccache caches PCH
# users only with the sloppiness below.
PCH_DIR := $(B)/pch/$(HOST_KEY)$(SAN_KEY)
PCH_HEADERS_strict := Eigen/Core Eigen/Geometry
PCH_HEADERS_loose := Eigen/Core Eigen/Geometry
PCH_HEADERS_test := Eigen/Core Eigen/Geometry gtest/gtest.h
PCH_KINDS := strict loose test
pch_kind = $(if $(filter $(STRICT_DIRS),$(1)),strict,$(if $(filter tests/unit/%,$(1)),test,loose))
PCH_FLAGS_check = -include $(PCH_DIR)/$(call pch_kind,$(1))/check_pch.hpp
PCH_GCH_check := $(foreach k,$(PCH_KINDS),$(PCH_DIR)/$(k)/check_pch.hpp.gch)
PCH_CCACHE_ENV := CCACHE_SLOPPINESS=pch_defines,time_macros
PCH_ENV_check := $(if $(findstring ccache,$(CXX)),$(PCH_CCACHE_ENV) )
# A representative source of each kind names the flags (flags_for).
PCH_AS_strict := control/x.cpp
PCH_AS_loose := tools/x.cpp
PCH_AS_test := tests/unit/x.cpp
# The header is rewritten only when its text changes; it names the flags, so
# a change of the check flags rebuilds the .gch (a stale one would only be
# skipped, see above).
define PCH_RULE
$(PCH_DIR)/$(1)/check_pch.hpp: FORCE
	@mkdir -p $$(@D)
	@{ echo '// Generated by the Makefile: check-mode precompiled header "$(1)", built with'; \
	  echo '// $(filter-out -I$(CONFIG_DIR),$(call flags_for,$(PCH_AS_$(1)),check))'; \
	  printf '#include <%s>\n' $(PCH_HEADERS_$(1)); } > $$@.tmp
	@cmp -s $$@.tmp $$@ && rm -f $$@.tmp || mv -f $$@.tmp $$@
$(PCH_DIR)/$(1)/check_pch.hpp.gch: $(PCH_DIR)/$(1)/check_pch.hpp | $(DEPS_STAMP)
	@$(if $(Q),echo "  PCH  $$@")
	$(Q)$(PCH_ENV_check)$(CXX) $$(call flags_for,$(PCH_AS_$(1)),check) -x c++-header -c $$< -o $$@
endef
$(foreach k,$(PCH_KINDS),$(eval $(call PCH_RULE,$(k))))

$(foreach x,$(MODES),$(eval $(call COMPILE_RULE,$(x))))

# Link outputs outlive a change of CONFIG or HOST_MARCH (build/bin is shared):
# each output folder remembers what it was linked for and relinks on change.
# stamp_rule <stamp file> <content>
define STAMP_RULE
$(1): FORCE
	@mkdir -p $$(@D)
	@echo '$(2)' | cmp -s - $$@ || echo '$(2)' > $$@
endef
BIN_STAMP := $(BIN)/.config
TEST_STAMP := $(TESTBIN)/.host
BENCH_STAMP := $(BENCHBIN)/.config
CALLGRIND_STAMP := $(CALLGRINDBIN)/.config
$(eval $(call STAMP_RULE,$(BIN_STAMP),$(CONFIG) $(HOST_MARCH)))
$(eval $(call STAMP_RULE,$(TEST_STAMP),$(HOST_MARCH)))
$(eval $(call STAMP_RULE,$(BENCH_STAMP),$(CONFIG) $(HOST_MARCH)))
$(eval $(call STAMP_RULE,$(CALLGRIND_STAMP),$(CONFIG)))
FORCE:

# ----------------------------------------------------- C library ----------
# build/lib/libomnileap.a: every control/ module (release) behind the C
# interface control/capi/omnileap_c.h, for other simulators and bridges.
# The programs in CLIB_PROGRAMS link the controller through this one archive
# (of their own build mode) instead of the module libraries, so a test proves
# the archive is complete.
CONTROL_MODULES := $(filter control/%,$(MODULES))
CLIB_PROGRAMS := tools/capi-example tools/omnileap-mujoco
OMNILEAP_LIB := $(B)/lib/libomnileap.a
CHECK_OMNILEAP_LIB := $(TESTBIN)/lib/libomnileap.a
clib_of = $(if $(filter check,$(1)),$(CHECK_OMNILEAP_LIB),$(OMNILEAP_LIB))
$(OMNILEAP_LIB): $(foreach m,$(CONTROL_MODULES),$(call objs_of,$(m),release)) $(BIN_STAMP)
$(CHECK_OMNILEAP_LIB): $(foreach m,$(CONTROL_MODULES),$(call objs_of,$(m),check))
$(OMNILEAP_LIB) $(CHECK_OMNILEAP_LIB):
	@mkdir -p $(@D)
	@rm -f $@
	@$(if $(Q),echo "  AR   $@")
	$(Q)ar rcs $@ $(filter %.o,$^)
lib: $(OMNILEAP_LIB)
# program_libs <program dir> <mode>
program_libs = $(if $(filter $(1),$(CLIB_PROGRAMS)),$(call clib_of,$(2)) \
  $(foreach m,$(filter-out control/%,$(filter $(MODULES),$(call closure,$(1)))),$(call lib_path,$(m),$(2))),$(call libs_of,$(1),$(2)))

# ------------------------------------------------------------ programs ----
# A test group whose sources define main() links gtest without gtest_main.
defines_main = $(shell grep -l '^int main' $(1)/*.cpp 2>/dev/null)
# $(1) program dir, $(2) mode, $(3) output file, $(4) stamp, $(5) extra link flags.
# LDLIBS_<program dir> (set in a rules.mk, read when the recipe runs): system
# libraries only that program links, e.g. LDLIBS_tools/omnileap-mujoco := -lmujoco.
define PROGRAM_RULES
$(3): $(call objs_of,$(1),$(2)) $(call program_libs,$(1),$(2)) $(4)
	@mkdir -p $$(@D)
	@$(if $(Q),echo "  LD   $$@")
	$(Q)$(CXX) $(MODE_FLAGS_$(2)) -o $$@ $$(filter %.o,$$^) -Wl,--start-group $$(filter %.a,$$^) -Wl,--end-group $(5) $$(LDLIBS_$(1)) $(LDLIBS_COMMON)
endef
TOOLS := $(foreach d,$(TOOL_DIRS),$(BIN)/$(notdir $(d)))
TEST_TOOLS := $(foreach d,$(TOOL_DIRS),$(TESTBIN)/bin/$(notdir $(d)))
TESTS := $(foreach d,$(TEST_DIRS),$(TESTBIN)/$(notdir $(d)))
BENCHES := $(foreach d,$(BENCH_DIRS),$(BENCHBIN)/$(notdir $(d)))
CALLGRIND_BENCHES := $(foreach d,$(BENCH_DIRS),$(CALLGRINDBIN)/$(notdir $(d)))
GTEST_LINK = $(if $(call defines_main,$(1)),-lgtest,-lgtest_main -lgtest)
# TOOL_LDFLAGS=-static links the host tools static (the VM scripts do).
$(foreach d,$(TOOL_DIRS),$(eval $(call PROGRAM_RULES,$(d),release,$(BIN)/$(notdir $(d)),$(BIN_STAMP),$(TOOL_LDFLAGS))))
$(foreach d,$(TOOL_DIRS),$(eval $(call PROGRAM_RULES,$(d),check,$(TESTBIN)/bin/$(notdir $(d)),$(TEST_STAMP))))
$(foreach d,$(TEST_DIRS),$(eval $(call PROGRAM_RULES,$(d),check,$(TESTBIN)/$(notdir $(d)),$(TEST_STAMP),$(call GTEST_LINK,$(d)))))
$(foreach d,$(BENCH_DIRS),$(eval $(call PROGRAM_RULES,$(d),release,$(BENCHBIN)/$(notdir $(d)),$(BENCH_STAMP))))
$(foreach d,$(BENCH_DIRS),$(eval $(call PROGRAM_RULES,$(d),callgrind,$(CALLGRINDBIN)/$(notdir $(d)),$(CALLGRIND_STAMP))))

# The robot binary (firmware/main): on the host for runs and tests like any
# tool, and for the robot computer as one static, stripped file.
ifneq ($(HAVE_ROBOT_MAIN),)
$(eval $(call PROGRAM_RULES,$(ROBOT_MAIN_DIR),release,$(BIN)/omnileap-fw,$(BIN_STAMP)))
$(eval $(call PROGRAM_RULES,$(ROBOT_MAIN_DIR),check,$(TESTBIN)/bin/omnileap-fw,$(TEST_STAMP)))
$(eval $(call PROGRAM_RULES,$(ROBOT_MAIN_DIR),robot,$(ROBOT_BIN),,-static -s))
TOOLS += $(BIN)/omnileap-fw
TEST_TOOLS += $(TESTBIN)/bin/omnileap-fw
endif
# The robot binary never carries the simulator: no hil/, tools/ or tests/
# module in its closure (tests/scripts/robot_binary_no_hil.sh checks the symbols).
ROBOT_MODULES := $(call closure,$(ROBOT_MAIN_DIR))
ifneq ($(filter hil/% tools/% tests/%,$(ROBOT_MODULES)),)
$(error firmware/main/DEPS reaches $(filter hil/% tools/% tests/%,$(ROBOT_MODULES)): the robot binary may link only control/, drivers/, firmware/ and platform/)
endif
robot: $(ROBOT_BIN)
	@echo "robot binary for $(ROBOT_CPU) ($(ROBOT_MARCH)): $(ROBOT_BIN), $$(stat -c %s $(ROBOT_BIN)) bytes"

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
	@bash tests/run_tests.sh --config $(CONFIG) --second $(SECOND_CONFIG) $(if $(SAN_KEY),--variant $(SAN_KEY))

# Only the groups that check the configuration itself run under the second config.
SECOND_CONFIG_GROUPS := config kinematics
second-config-tests: $(filter $(addprefix $(TESTBIN)/,$(SECOND_CONFIG_GROUPS)),$(TESTS))

bench: $(BENCHES) $(CALLGRIND_BENCHES) $(TOOLS) $(BENCH_EXTRA_DEPS)
	@bash tests/bench/run_bench.sh

# The main job needs one tool: build that first (make tools builds the rest).
run: $(BIN)/omnileap-sim
	@bash tools/run-main-job.sh

# The golden logs that make test replays into the firmware (tests/data/replay/):
# recorded and checked by the same (check-mode) tools the test uses.
goldens: $(TESTBIN)/bin/omnileap-fw-sim $(TESTBIN)/bin/omnileap-replay
	@bash tests/data/replay/record.sh $(TESTBIN)/bin

# Downloads (the image's and the VM scripts' kernel .deb, tools/image/vm_lib.sh)
# are cached in build/downloads/, which `make clean` keeps (no second
# 70 MB download) and `make distclean` removes.
DOWNLOAD_CACHE := $(B)/downloads
clean:
	@if [ -d $(B) ]; then find $(B) -mindepth 1 -maxdepth 1 ! -path $(DOWNLOAD_CACHE) -exec rm -rf {} +; fi
distclean:
	rm -rf $(B)

# Prints the build's view of itself (make print-targets).
print-targets:
	@echo "host: $(HOST_MARCH) (objects in build/obj/$(CONFIG)/$(HOST_KEY)/)"
	@echo "robot: $(ROBOT_CPU) $(ROBOT_MARCH) (objects in build/obj/$(CONFIG)/$(ROBOT_KEY)/robot/)$(if $(ROBOT_WORKAROUND), with the GCC 12 AVX-512 header workaround)"

.PHONY: all lib tools tests-build test second-config-tests bench run robot goldens clean distclean deps fuzz print-targets FORCE

DEPFILES := $(shell find $(B)/obj -name '*.d' 2>/dev/null)
-include $(DEPFILES)
print-%: ; @echo '$* = $($*)'
