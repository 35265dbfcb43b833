# libFuzzer targets (clang++ 14, ASan + UBSan), built straight from the
# driver sources with the strict flags (not from the g++ libraries).
#   make fuzz        builds build/fuzz/<target> and runs each for 1,000,000 executions
#   make fuzz-smoke  runs each for ~3 s (tests/scripts/fuzz_smoke.sh)
#   make fuzz-build  only builds
# Corpora are seeded from tests/fuzz/make_seeds.sh into build/fuzz/corpus/<target>/;
# crash inputs land in build/fuzz/artifacts/.
FUZZ_CXX ?= $(firstword $(shell command -v clang++-14 clang++ 2>/dev/null))
FUZZ_DIR := $(B)/fuzz
FUZZ_RUNS ?= 1000000
FUZZ_SMOKE_SECONDS ?= 3
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
FUZZ_CFLAGS := $(CXXSTD) -isystem $(EIGEN_INC) -I. -I$(CONFIG_DIR) -DEIGEN_RUNTIME_NO_MALLOC \
  -O1 -g $(FUZZ_SAN) -MMD -MP

FUZZ_SRCS_candump_line := drivers/canlog/candump_line.cpp drivers/canlog/candump_reader.cpp
FUZZ_SRCS_actuator := drivers/actuator/actuator_protocol.cpp
FUZZ_SRCS_imu := drivers/imu/imu_frames.cpp
FUZZ_SRCS_slcan := $(wildcard drivers/slcan/slcan_codec.cpp)
# The SLCAN target exists once the bus engineer's codec does.
FUZZ_TARGETS := candump_line actuator imu $(if $(FUZZ_SRCS_slcan),slcan)
FUZZ_BINS := $(addprefix $(FUZZ_DIR)/,$(FUZZ_TARGETS))

# Driver sources: the no-heap folders' strict flags, under clang.
$(FUZZ_DIR)/obj/drivers/%.o: drivers/%.cpp
	@mkdir -p $(@D)
	@echo "  FUZZCXX $<"
	@$(FUZZ_CXX) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link $(STRICT_FLAGS) -c $< -o $@
$(FUZZ_DIR)/obj/tests/fuzz/%.o: tests/fuzz/%.cpp
	@mkdir -p $(@D)
	@echo "  FUZZCXX $<"
	@$(FUZZ_CXX) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link $(LOOSE_FLAGS) -c $< -o $@

define FUZZ_RULES
$(FUZZ_DIR)/$(1): $(FUZZ_DIR)/obj/tests/fuzz/fuzz_$(1).o $(patsubst %.cpp,$(FUZZ_DIR)/obj/%.o,$(FUZZ_SRCS_$(1)))
	@mkdir -p $$(@D)
	@echo "  FUZZLD  $$@"
	@$(FUZZ_CXX) $(FUZZ_SAN) -fsanitize=fuzzer -o $$@ $$^
endef
$(foreach t,$(FUZZ_TARGETS),$(eval $(call FUZZ_RULES,$(t))))

fuzz-check-compiler:
	@if [ -z "$(FUZZ_CXX)" ]; then echo "fuzz: clang++ not found (apt-get install clang-14)"; exit 1; fi

fuzz-build: fuzz-check-compiler $(FUZZ_BINS)

fuzz-corpus: tests/fuzz/make_seeds.sh
	@bash tests/fuzz/make_seeds.sh $(FUZZ_DIR)/corpus

# run <target> <libFuzzer limit option>
fuzz_run = mkdir -p $(FUZZ_DIR)/artifacts/$(1) && \
  echo "== fuzz $(1) ($(2))" && \
  $(FUZZ_DIR)/$(1) $(2) -max_len=512 -print_final_stats=1 -artifact_prefix=$(FUZZ_DIR)/artifacts/$(1)/ \
    $(FUZZ_DIR)/corpus/$(1) 2>$(FUZZ_DIR)/$(1).log || { tail -n 40 $(FUZZ_DIR)/$(1).log; exit 1; }; \
  grep -E '^stat::number_of_executed_units|^Done' $(FUZZ_DIR)/$(1).log | tr '\n' ' '; echo

fuzz: fuzz-build fuzz-corpus
	@set -e; $(foreach t,$(FUZZ_TARGETS),$(call fuzz_run,$(t),-runs=$(FUZZ_RUNS));)
	$(if $(FUZZ_SRCS_slcan),,@echo "fuzz: drivers/slcan/slcan_codec.cpp not present, SLCAN target skipped")

fuzz-smoke: fuzz-build fuzz-corpus
	@set -e; $(foreach t,$(FUZZ_TARGETS),$(call fuzz_run,$(t),-max_total_time=$(FUZZ_SMOKE_SECONDS));)

-include $(shell find $(FUZZ_DIR)/obj -name '*.d' 2>/dev/null)

.PHONY: fuzz fuzz-smoke fuzz-build fuzz-corpus fuzz-check-compiler
