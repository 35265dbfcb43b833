#!/usr/bin/env bash
# The robot image boots and takes its hardware CAN path (tools/image/boot_image.sh
# --can-hw, ~1 min under QEMU TCG): four emulated SJA1000 controllers
# (QEMU kvaser_pci) become can0..can3, the init sets 1 Mbit/s through
# omnileap-canup (the kernel refuses "up" on a CAN controller without a bit
# rate), txqueuelen 1000, raises them, and starts the firmware on core 1
# with no real-time warning; with no motors on the buses it must stop at
# start-up naming the silent motors (exit 1); its logs must land on an
# ext4 disk labelled OMNILEAP and be there after power-off. The image is the one
# tests/scripts/image_reproducible.sh built (build/image-test/repro/a), or
# one built here the same way. Skipped (77) when qemu, cpio or busybox are
# missing or the kernel package cannot be downloaded.
set -u
unset MAKEFLAGS MFLAGS MAKELEVEL
cd "$(dirname "$0")/../.." || exit 2
. tools/image/vm_lib.sh
vm_need_tools cpio objcopy
img=build/image-test/repro/a
if [ ! -f "$img/manifest.txt" ]; then
  config=${OMNILEAP_CONFIG:-mini_cheetah}
  vm_robot_binary && fw=$VM_FW
  vm_fetch_kernel
  img=build/image-test/can-hw-image
  bash tools/image/build_image.sh --fw "$fw" --out "$img" --config "$config" > build/image-test/can-hw-image.log 2>&1 \
    || { tail -5 build/image-test/can-hw-image.log; echo "FAIL: building the image"; exit 1; }
fi
bash tools/image/boot_image.sh --image "$img" --can-hw --work build/image-test/can-hw --timeout 600
