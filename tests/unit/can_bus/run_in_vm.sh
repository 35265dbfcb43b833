#!/usr/bin/env bash
# Runs the whole can_bus and slcan unit test binaries on real SocketCAN
# (vcan) inside a small QEMU VM, for hosts whose kernel has no CAN (the
# recipe and the boot block are in tests/vm/vm_lib.sh). make test and make
# hil run the SocketCAN tests the host skips in their VM (tests/vm/hil.sh,
# case socketcan); this script, by hand, also runs the rest of both
# binaries there (~1 min under TCG). From the repository root:
#
#   bash tests/unit/can_bus/run_in_vm.sh [--help]
#
# Needs: qemu-system-x86 busybox-static (Debian), gtest static libraries,
# network access for "apt-get download" of the Debian RT kernel (cached in
# build/vm-can/). Exit 0 = both test binaries passed in the VM, 77 = a tool
# is missing (reason on the last line), anything else = failure.
set -u
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then sed -n 2,14p "$0"; exit 0; fi
[ $# -eq 0 ] || { echo "run_in_vm.sh: unknown argument $1 (try --help)" >&2; exit 2; }
cd "$(dirname "$0")/../../.." || exit 2
. tests/vm/vm_lib.sh   # the VM boot block shared with tests/vm/fw_on_vcan.sh
vm_need_tools
w=build/vm-can
vm_fetch_kernel "$w"

# Static test binaries for a generic x86-64 CPU (TCG has no AVX-512).
# Without the no_heap tests: their counting malloc (tests/counting_allocator/
# counting_allocator.hpp) cannot link against a static libc (malloc.o
# defines malloc too); they are about allocation, not SocketCAN, and run on
# the host in make test.
vm_srcs() { ls "$1"/*.cpp | grep -v '/no_heap_test\.cpp$'; }
flags="-std=c++17 -O1 -g -march=x86-64-v2 -I. -Ilinker-free-config/mini_cheetah -isystem /usr/include/eigen3 -DEIGEN_RUNTIME_NO_MALLOC"
g++ $flags -static $(vm_srcs tests/unit/can_bus) drivers/can/*.cpp -o "$w/can_bus_test" -lgtest_main -lgtest -lpthread 2>"$w/build.log" || { cat "$w/build.log"; exit 1; }
g++ $flags -static $(vm_srcs tests/unit/slcan) drivers/can/*.cpp drivers/slcan/*.cpp hil/emulator/slcan_adapter_emulator.cpp \
  -o "$w/slcan_test" -lgtest_main -lgtest -lpthread -lutil 2>>"$w/build.log" || { cat "$w/build.log"; exit 1; }

r="$w/initrd"
vm_initrd_root "$r" || exit 1
cp "$w/can_bus_test" "$w/slcan_test" "$r/bin/"
{
  vm_init_preamble
  # vcan0 and vcan2 up; vcan1 created but left down (the tests' down-interface case).
  vm_add_vcan 0 2
  cat <<'INIT'
ip link add dev vcan1 type vcan
/bin/can_bus_test --gtest_color=no; echo "VMRESULT can_bus $?"
/bin/slcan_test --gtest_color=no; echo "VMRESULT slcan $?"
poweroff -f
INIT
} > "$r/init"
chmod +x "$r/init"
vm_pack "$r" "$w/initrd.gz" || { echo "initramfs packing failed"; exit 1; }
vm_boot "$w/initrd.gz" "$w/vm.log" 900
grep -E '^\[  (PASSED|FAILED|SKIPPED) |Failure|VMRESULT' "$w/vm.log"
ok=$(grep -c -E '^VMRESULT [a-z_]+ 0$' "$w/vm.log")
[ "$ok" -eq 2 ] || { echo "VM run failed, log: $w/vm.log"; exit 1; }
echo "both test binaries passed on vcan in the VM (kernel $VM_KVER); log: $w/vm.log"
