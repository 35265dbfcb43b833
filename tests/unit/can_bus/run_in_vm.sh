#!/usr/bin/env bash
# Runs the can_bus and slcan unit tests on real SocketCAN (vcan) inside a
# small QEMU VM, for hosts whose kernel has no CAN (recipe:
# /work/shared/notes/vcan-vm.md). Not part of "make test" (it takes ~1 min
# under TCG); run it by hand from the repository root:
#
#   bash tests/unit/can_bus/run_in_vm.sh [--help]
#
# Needs: qemu-system-x86 busybox-static (Debian), gtest static libraries,
# network access for "apt-get download" of the Debian RT kernel (cached in
# build/vm-can/). Exit 0 = both test binaries passed in the VM, 77 = a tool
# is missing (reason on the last line), anything else = failure.
set -u
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then sed -n 2,12p "$0"; exit 0; fi
[ $# -eq 0 ] || { echo "run_in_vm.sh: unknown argument $1 (try --help)" >&2; exit 2; }
cd "$(dirname "$0")/../../.." || exit 2
for t in qemu-system-x86_64 busybox gzip apt-get dpkg; do
  command -v $t >/dev/null || { echo "skipped: $t not installed (apt-get install --no-install-recommends qemu-system-x86 busybox-static)"; exit 77; }
done
w=build/vm-can
mkdir -p "$w"
kpkg=$(apt-cache depends linux-image-rt-amd64 2>/dev/null | awk '/Depends: linux-image/{print $2; exit}')
[ -n "$kpkg" ] || { echo "skipped: apt-cache knows no linux-image-rt-amd64"; exit 77; }
if [ ! -d "$w/kroot/lib/modules" ]; then
  (cd "$w" && apt-get download "$kpkg" >/dev/null 2>&1) || { echo "skipped: apt-get download $kpkg failed"; exit 77; }
  dpkg -x "$w"/"$kpkg"_*.deb "$w/kroot" || exit 1
fi
kver=$(ls "$w/kroot/lib/modules" | head -1)
kdir="$w/kroot/lib/modules/$kver/kernel"

# Static test binaries for a generic x86-64 CPU (TCG has no AVX-512).
flags="-std=c++17 -O1 -g -march=x86-64-v2 -I. -Ilinker-free-config -Ilinker-free-config/mini_cheetah -isystem /usr/include/eigen3 -DEIGEN_RUNTIME_NO_MALLOC"
g++ $flags -static tests/unit/can_bus/*.cpp drivers/can/*.cpp -o "$w/can_bus_test" -lgtest_main -lgtest -lpthread 2>"$w/build.log" || { cat "$w/build.log"; exit 1; }
g++ $flags -static tests/unit/slcan/*.cpp drivers/can/*.cpp drivers/slcan/*.cpp hil/emulator/slcan_adapter_emulator.cpp \
  -o "$w/slcan_test" -lgtest_main -lgtest -lpthread -lutil 2>>"$w/build.log" || { cat "$w/build.log"; exit 1; }

r="$w/initrd"
rm -rf "$r" && mkdir -p "$r"/{bin,proc,sys,dev,tmp,mod}
cp "$(command -v busybox)" "$r/bin/busybox"
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  cp "$kdir/$m" "$r/mod/" || exit 1
done
cp "$w/can_bus_test" "$w/slcan_test" "$r/bin/"
cat > "$r/init" <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
mkdir -p /dev/pts && mount -t devpts devpts /dev/pts; mount -t tmpfs tmp /tmp
for m in can can-raw can-dev vcan; do insmod /mod/$m.ko || echo "insmod $m failed"; done
ip link add dev vcan0 type vcan && ip link set up vcan0
ip link add dev vcan1 type vcan
ip link add dev vcan2 type vcan && ip link set up vcan2
/bin/can_bus_test --gtest_color=no; echo "VMRESULT can_bus $?"
/bin/slcan_test --gtest_color=no; echo "VMRESULT slcan $?"
poweroff -f
INIT
chmod +x "$r/init"
(cd "$r" && find . | busybox cpio -o -H newc 2>/dev/null | gzip -1 > ../initrd.gz)
timeout 900 qemu-system-x86_64 -accel tcg -cpu max -smp 2 -m 512 -nographic -no-reboot \
  -kernel "$w/kroot/boot/vmlinuz-$kver" -initrd "$w/initrd.gz" \
  -append "console=ttyS0 quiet panic=-1" > "$w/vm.log" 2>&1
grep -E '^\[  (PASSED|FAILED|SKIPPED) |Failure|VMRESULT' "$w/vm.log"
ok=$(tr -d '\r' < "$w/vm.log" | grep -c -E '^VMRESULT [a-z_]+ 0$')
[ "$ok" -eq 2 ] || { echo "VM run failed, log: $w/vm.log"; exit 1; }
echo "both test binaries passed on vcan in the VM (kernel $kver); log: $w/vm.log"
