# make hil: the HIL cases on vcan in one QEMU VM (tests/vm/hil.sh); make
# test runs its short form (tests/scripts/hil_short.sh).
#
# The VM runs static binaries. The firmware, omnileap-replay and the
# SocketCAN unit tests are linked from the check objects that make test
# builds anyway (one link each, no second compile); the firmware and the
# replay from the same objects, so a log recorded in the VM replays
# bit-identically there. The can_bus group's no_heap_test is left out: its
# counting malloc cannot link against a static libc, and it runs on the
# host (gtest's linker warning about getaddrinfo in a static binary, which
# the tests never call, is filtered). The robot emulator (make hil only) is the release build: its model
# step at -O1 under TCG (~5 ms) is a quarter of the firmware's 20 ms wall
# tick; its output is recorded, never compared with another build's.
HIL_BIN := $(B)/hil/bin
HIL_SHORT_STATIC := $(HIL_BIN)/omnileap-fw $(HIL_BIN)/omnileap-replay $(HIL_BIN)/can_bus_test
HIL_STATIC := $(HIL_SHORT_STATIC) $(HIL_BIN)/omnileap-robot-emu
$(eval $(call PROGRAM_RULES,$(ROBOT_MAIN_DIR),check,$(HIL_BIN)/omnileap-fw,$(TEST_STAMP),-static -s))
$(eval $(call PROGRAM_RULES,tools/omnileap-robot-emu,release,$(HIL_BIN)/omnileap-robot-emu,$(BIN_STAMP),-static -s))
$(eval $(call PROGRAM_RULES,tools/omnileap-replay,check,$(HIL_BIN)/omnileap-replay,$(TEST_STAMP),-static -s))
HIL_CAN_TEST_OBJS := $(filter-out %/no_heap_test.o,$(call objs_of,tests/unit/can_bus,check))
$(HIL_BIN)/can_bus_test: $(HIL_CAN_TEST_OBJS) $(call program_libs,tests/unit/can_bus,check) $(TEST_STAMP)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LD   $@")
	$(Q)$(CXX) $(MODE_FLAGS_check) -o $@ $(filter %.o,$^) -Wl,--start-group $(filter %.a,$^) -Wl,--end-group -static -s -lgtest_main -lgtest $(LDLIBS_COMMON) 2> $@.ld; \
	  rc=$$?; grep -v -e "getaddrinfo' in statically linked" -e 'StreamingListener::SocketWriter::MakeConnection' $@.ld >&2; rm -f $@.ld; exit $$rc

# The short form in make test (tests/scripts/hil_short.sh). Not in the
# sanitizer build: ASan cannot link static.
ifeq ($(SAN_KEY),)
TEST_EXTRA_DEPS += $(HIL_SHORT_STATIC)
endif

hil: $(HIL_STATIC)
	@bash tools/install-deps.sh --vm
	@bash tests/vm/hil.sh --bin $(HIL_BIN) $(HIL_IMAGE_ARGS) || { rc=$$?; [ $$rc -ne 77 ] || echo "make hil: the VM cannot be prepared (the reason above)"; exit 1; }

.PHONY: hil
