#!/usr/bin/env bash
# omnileap-fw on real SocketCAN (vcan) inside a small QEMU VM, for hosts whose
# kernel has no CAN (recipe: /work/shared/notes/vcan-vm.md; the VM set-up is
# the one of tests/unit/can_bus/run_in_vm.sh). In the VM: five vcan
# interfaces, omnileap-robot-emu --can vcan0..vcan4 (the built-in model
# behind emulated motor boards + IMU) as one process, and the static
# omnileap-fw --can vcan0,...,vcan4 --program 0:0.1 as another, through
# start-up, stand and one jump; checks the firmware's exit status and its
# candump-format log (frames sent and received on all five buses).
# Not part of "make test" (a few minutes: static build + TCG). From the repository root:
#
#   bash tests/vm/fw_on_vcan.sh [--help]
#
# The two binaries are built static for a generic x86-64 CPU (TCG has no
# AVX-512) into build/vm-fw/. The firmware runs with --no-rt in the VM (TCG
# timing is not the robot's; real-time figures come from the host, see
# tools/omnileap-fw/timing_report.sh). Exit 0 = pass, 1 = fail, 2 = usage,
# 77 = skipped (qemu/busybox/kernel missing; reason on the last line).
set -u
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then sed -n 2,18p "$0" | sed 's/^# \{0,1\}//'; exit 0; fi
[ $# -eq 0 ] || { echo "fw_on_vcan.sh: unknown argument $1 (try --help)" >&2; exit 2; }
cd "$(dirname "$0")/../.." || exit 2
for t in qemu-system-x86_64 busybox gzip apt-get dpkg; do
  command -v $t >/dev/null || { echo "skipped: $t not installed (apt-get install --no-install-recommends qemu-system-x86 busybox-static)"; exit 77; }
done
k=build/vm-can   # kernel cache shared with tests/unit/can_bus/run_in_vm.sh
w=build/vm-fw
mkdir -p "$k" "$w/obj"
kpkg=$(apt-cache depends linux-image-rt-amd64 2>/dev/null | awk '/Depends: linux-image/{print $2; exit}')
if [ ! -d "$k/kroot/lib/modules" ]; then
  [ -n "$kpkg" ] || { echo "skipped: apt-cache knows no linux-image-rt-amd64"; exit 77; }
  (cd "$k" && apt-get download "$kpkg" >/dev/null 2>&1) || { echo "skipped: apt-get download $kpkg failed"; exit 77; }
  dpkg -x "$k"/"$kpkg"_*.deb "$k/kroot" || exit 1
fi
kver=$(ls "$k/kroot/lib/modules" | head -1)
kdir="$k/kroot/lib/modules/$kver/kernel"

# ---- static binaries for a generic CPU (objects cached in build/vm-fw/obj)
flags="-std=c++17 -O2 -march=x86-64-v2 -DNDEBUG -I. -Ilinker-free-config -Ilinker-free-config/mini_cheetah -isystem /usr/include/eigen3 -DEIGEN_RUNTIME_NO_MALLOC -fno-exceptions -fno-rtti"
srcs=$(for d in $(cat tools/omnileap-fw/LIBS tools/omnileap-robot-emu/LIBS); do ls $d/*.cpp 2>/dev/null; done | sort -u)
: > "$w/build.log"
echo "$srcs" | xargs -P 2 -I{} sh -c 'o='"$w"'/obj/$(echo {} | tr / _).o; [ "$o" -nt {} ] || g++ '"$flags"' -c {} -o "$o"' >>"$w/build.log" 2>&1 \
  || { tail -30 "$w/build.log"; echo "static build of the libraries failed"; exit 1; }
objs=$(for s in $srcs; do echo "$w/obj/$(echo $s | tr / _).o"; done)
g++ $flags -fexceptions -frtti -static tools/omnileap-fw/*.cpp $objs -o "$w/omnileap-fw" -lpthread 2>>"$w/build.log" \
  || { tail -30 "$w/build.log"; echo "link of omnileap-fw failed"; exit 1; }
g++ $flags -static tools/omnileap-robot-emu/*.cpp $objs -o "$w/omnileap-robot-emu" -lpthread -lutil 2>>"$w/build.log" \
  || { tail -30 "$w/build.log"; echo "link of omnileap-robot-emu failed"; exit 1; }

# ---- initramfs
r="$w/initrd"
rm -rf "$r" && mkdir -p "$r"/{bin,proc,sys,dev,tmp,mod}
cp "$(command -v busybox)" "$r/bin/busybox"
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  cp "$kdir/$m" "$r/mod/" || exit 1
done
cp "$w/omnileap-fw" "$w/omnileap-robot-emu" "$r/bin/"
cat > "$r/init" <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
mount -t tmpfs tmp /tmp
for m in can can-raw can-dev vcan; do insmod /mod/$m.ko || echo "insmod $m failed"; done
for i in 0 1 2 3 4; do ip link add dev vcan$i type vcan && ip link set up vcan$i; done
/bin/omnileap-robot-emu --can vcan0,vcan1,vcan2,vcan3,vcan4 > /tmp/emu.out 2>&1 &
emu=$!
sleep 1
/bin/omnileap-fw --can vcan0,vcan1,vcan2,vcan3,vcan4 --startup-hold 5 --program 0:0.1 --ticks 6000 --no-rt --log-can /tmp/fw.log
echo "VMRESULT fw $?"
kill $emu; sleep 0.2; cat /tmp/emu.out
echo "VMLOG lines $(wc -l < /tmp/fw.log)"
for i in 0 1 2 3 4; do
  echo "VMLOG vcan$i T $(grep -c " vcan$i .* T$" /tmp/fw.log) R $(grep -c " vcan$i .* R$" /tmp/fw.log)"
done
echo "VMLOG badlines $(grep -cvE '^\([0-9]+\.[0-9]{6}\) vcan[0-4] [0-9A-F]{3,8}#[0-9A-F]* [TR]$' /tmp/fw.log)"
head -3 /tmp/fw.log
poweroff -f
INIT
chmod +x "$r/init"
(cd "$r" && find . | busybox cpio -o -H newc 2>/dev/null | gzip -1 > ../initrd.gz)
timeout 900 qemu-system-x86_64 -accel tcg -cpu max -smp 2 -m 512 -nographic -no-reboot \
  -kernel "$k/kroot/boot/vmlinuz-$kver" -initrd "$w/initrd.gz" \
  -append "console=ttyS0 quiet panic=-1" > "$w/vm.log" 2>&1
tr -d '\r' < "$w/vm.log" | grep -E 'omnileap|VMRESULT|VMLOG|warning' | grep -v '^\s*$'
log=$(tr -d '\r' < "$w/vm.log")
# The robot emulator's pace under TCG: model ticks done while the firmware ran 6000.
emu_ticks=$(sed -n 's/^omnileap-robot-emu: \([0-9]*\) ticks.*/\1/p' <<<"$log")
[ -n "$emu_ticks" ] && echo "robot emulator in the VM: $emu_ticks model ticks during the firmware's 6000 ($((emu_ticks * 100 / 6000)) % of real time)"
grep -q '^VMRESULT fw 0$' <<<"$log" || { echo "FAIL: omnileap-fw in the VM did not exit 0 (an emulator below ~100 % of real time trips the firmware's 5-tick reply watchdog); log: $w/vm.log"; exit 1; }
grep -q 'jumps issued 1, started 1, landed 1' <<<"$log" || { echo "FAIL: no jump landed; log: $w/vm.log"; exit 1; }
grep -q '^VMLOG badlines 0$' <<<"$log" || { echo "FAIL: CAN log not in candump format; log: $w/vm.log"; exit 1; }
for i in 0 1 2 3; do
  grep -qE "^VMLOG vcan$i T [1-9][0-9]* R [1-9][0-9]*$" <<<"$log" || { echo "FAIL: no traffic both ways on vcan$i"; exit 1; }
done
grep -qE "^VMLOG vcan4 T [0-9]+ R [1-9][0-9]*$" <<<"$log" || { echo "FAIL: no IMU frames on vcan4"; exit 1; }
echo "fw_on_vcan: ok: omnileap-fw ran start-up, stand and one jump on vcan0..4 in the VM (kernel $kver); log: $w/vm.log"
