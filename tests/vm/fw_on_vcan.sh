#!/usr/bin/env bash
# omnileap-fw on real SocketCAN (vcan) inside a small QEMU VM, for hosts whose
# kernel has no CAN (the recipe and the boot block, shared with
# tests/unit/can_bus/run_in_vm.sh, are in tests/vm/vm_lib.sh; the case's VM
# lines and checks, shared with make hil, in tests/vm/fw_vcan_case.sh). In the VM: five
# vcan interfaces, omnileap-robot-emu --can vcan0..vcan4 --lockstep (the
# built-in model behind emulated motor boards + IMU, one 1 ms model tick per
# command set, so TCG's slowness cannot starve the firmware of replies) and
# the static omnileap-fw --can vcan0,...,vcan4 --program 0:0.1 --tick-us 20000
# --no-overrun-safe (20 ms of wall time per 1 ms robot tick, budgets x20; TCG's
# first-use code translation makes stages take up to ~130 ms, so the stage
# overrun policy only counts; the actuator/IMU watchdogs and every other
# safe-state cause unchanged), through start-up, stand and one jump. Checks:
# the firmware exits 0, never entered the safe state, ends in run mode with
# one jump started and landed;
# its candump-format log has, on each motor bus vcan0..3, exactly 3 commands
# per tick + 3 enter-motor-mode frames sent, and every reply (3 per bus per
# tick) and IMU frame (3 per tick on vcan4) received but those still in
# flight when the firmware stopped (the last tick's, and L more sets if the
# emulator ended L <= 5 ticks behind; same L on every bus).
# Reported, not asserted: reply gaps (ticks on which a reply came a tick
# late, when the VM stalled for longer than a wall tick) and stage overruns.
# Not part of "make test" (a few minutes: static build + TCG). From the repository root:
#
#   bash tests/vm/fw_on_vcan.sh [--help] [--ticks N] [--tick-us US] [--check-only]
#
# --ticks N (default 4000) firmware ticks; --tick-us US (default 20000) its wall tick;
# --check-only: no build, no VM: the checks on the last run's build/vm-fw/vm.log.
# The two binaries are built static for a generic x86-64 CPU (TCG has no
# AVX-512) by the normal Makefile into its own build tree build/vm-fw/tree/
# (B=, HOST_MARCH/ROBOT_MARCH=-march=x86-64-v2; objects and header dependencies kept between
# runs as in build/, CXX taken from the environment, e.g. "ccache g++";
# "[k/N] CXX" progress). The packages
# (qemu-system-x86, busybox-static) come from tools/install-deps.sh --vm
# (installed as root, else the command is printed and the run skipped); the
# RT kernel is downloaded once into build/downloads/ (tools/image/vm_lib.sh),
# which make clean keeps and make distclean removes. Progress: the build's
# lines, then one line every 30 s while the VM runs (~3 min, up to 25 min on
# a loaded host). The firmware runs with --no-rt in the VM (TCG
# timing is not the robot's; real-time figures come from the host, see
# tools/omnileap-fw-sim/timing_report.sh). Exit 0 = pass, 1 = fail, 2 = usage,
# 77 = skipped (qemu/busybox/kernel missing; reason on the last line).
set -u
ticks=4000
tick_us=20000
check_only=0
while [ $# -gt 0 ]; do
  case "$1" in
    --check-only) check_only=1; shift ;;
    --help|-h) sed -n 2,42p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --ticks) ticks=${2:-}; shift 2 || true ;;
    --tick-us) tick_us=${2:-}; shift 2 || true ;;
    *) echo "fw_on_vcan.sh: unknown argument $1 (try --help)" >&2; exit 2 ;;
  esac
done
[[ "$ticks" =~ ^[0-9]+$ ]] && [ "$ticks" -ge 4000 ] || { echo "fw_on_vcan.sh: --ticks takes a whole number >= 4000 (start-up + one jump)" >&2; exit 2; }
[[ "$tick_us" =~ ^[0-9]+$ ]] && [ "$tick_us" -ge 1000 ] || { echo "fw_on_vcan.sh: --tick-us takes a whole number >= 1000" >&2; exit 2; }
cd "$(dirname "$0")/../.." || exit 2
. tests/vm/vm_lib.sh
. tests/vm/fw_vcan_case.sh   # the VM lines and checks of this case, shared with make hil
w=build/vm-fw
if [ $check_only -eq 0 ]; then  # (build + boot; not indented: most of the script)
vm_need_tools
vm_fetch_kernel   # kernel cache shared with tests/unit/can_bus/run_in_vm.sh
mkdir -p "$w"
t_start=$(date +%s)

# ---- static binaries for a generic CPU: the Makefile's rules in a tree of
# their own (the emulator is a host tool: its static x86-64-v2 build must not
# replace build/bin/'s). The firmware is the robot binary (make robot) for a
# "robot computer" that is the VM's emulated x86-64-v2 CPU.
tree=$w/tree
echo "building static omnileap-fw and omnileap-robot-emu for x86-64-v2 into $tree"
make --no-print-directory B="$tree" HOST_MARCH=-march=x86-64-v2 TOOL_LDFLAGS=-static \
  ROBOT_CPU=vm-x86-64-v2 ROBOT_MARCH=-march=x86-64-v2 \
  robot "$tree/bin/omnileap-robot-emu" 2>&1 | tee "$w/build.log" | grep -v 'statically linked applications'
[ "${PIPESTATUS[0]}" -eq 0 ] || { tail -30 "$w/build.log"; echo "static build failed (log: $w/build.log)"; exit 1; }
cp "$tree/robot/mini_cheetah/vm-x86-64-v2/omnileap-fw" "$tree/bin/omnileap-robot-emu" "$w/"
t_built=$(date +%s)

# ---- initramfs
r="$w/initrd"
vm_initrd_root "$r" || exit 1
cp "$w/omnileap-fw" "$w/omnileap-robot-emu" "$r/bin/"
{
  vm_init_preamble
  vm_add_vcan 0 1 2 3 4
  fw_vcan_init "$ticks" "$tick_us"
  echo "head -3 /tmp/fw.log"
  echo "poweroff -f"
} > "$r/init"
chmod +x "$r/init"
vm_pack "$r" "$w/initrd.gz" || { echo "initramfs packing failed"; exit 1; }
vm_boot "$w/initrd.gz" "$w/vm.log" 900
t_end=$(date +%s)
echo "fw_on_vcan: static build $((t_built - t_start)) s, VM $((t_end - t_built)) s (boot + run, TCG)"
fi
[ -f "$w/vm.log" ] || { echo "FAIL: no $w/vm.log (run without --check-only first)"; exit 1; }
log=$(cat "$w/vm.log")
grep -E 'omnileap|VMRESULT|VMLOG|warning' <<<"$log" | grep -v '^\s*$'

summary=$(fw_vcan_check "$log" "$ticks" "$tick_us") || { echo "$summary; log: $w/vm.log"; exit 1; }
echo "fw_on_vcan: $summary"
echo "fw_on_vcan: ok: omnileap-fw ran start-up, stand and one jump on vcan0..4 in the VM (kernel ${VM_KVER:-of the last run}, $ticks ticks at $tick_us us); log: $w/vm.log"
