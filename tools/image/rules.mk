# The robot image (tools/image/README.md): make image, make image-boot.
IMAGE_DIR := $(B)/image
# The test-only overlay's emulator: a host tool, linked static (the image
# has no libc of its own) and stripped, from the check objects that make
# test builds anyway; never part of build/image/.
IMAGE_TEST_DIR := $(B)/image-test
IMAGE_TEST_EMU := $(IMAGE_TEST_DIR)/omnileap-robot-emu
$(eval $(call PROGRAM_RULES,tools/omnileap-robot-emu,check,$(IMAGE_TEST_EMU),$(TEST_STAMP),-static -s))
# The robot program from the same check objects, static and stripped: the
# stand-in robot binary of tests/scripts/image_reproducible.sh when make robot
# has not run (one link; the robot binary's own -O3 objects are not part of
# make test). Not in the sanitizer build: ASan cannot link static.
IMAGE_TEST_FW := $(IMAGE_TEST_DIR)/omnileap-fw
$(eval $(call PROGRAM_RULES,$(ROBOT_MAIN_DIR),check,$(IMAGE_TEST_FW),$(TEST_STAMP),-static -s))
ifeq ($(SAN_KEY),)
TEST_EXTRA_DEPS += $(IMAGE_TEST_FW)
endif

image: $(ROBOT_BIN)
	@bash tools/image/build_image.sh --fw $(ROBOT_BIN) --out $(IMAGE_DIR) --config $(CONFIG) --cpu $(ROBOT_CPU) --march "$(ROBOT_MARCH)"

image-boot: image $(IMAGE_TEST_EMU)
	@bash tools/install-deps.sh --vm
	@bash tools/image/boot_image.sh --image $(IMAGE_DIR) --emu $(IMAGE_TEST_EMU) --work $(IMAGE_TEST_DIR)

.PHONY: image image-boot

# make hil boots the image too, after its own VM (case image_boot of
# tests/vm/hil.sh): the check of make image-boot, counted with the others.
hil: image $(IMAGE_TEST_EMU)
HIL_IMAGE_ARGS = --image $(IMAGE_DIR) --image-emu $(IMAGE_TEST_EMU)
