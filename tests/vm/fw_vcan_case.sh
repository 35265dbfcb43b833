# The firmware against omnileap-robot-emu --lockstep on vcan0..4 inside the
# VM: the lines of the VM's /init that run it, and the checks on its console
# output. Sourced (from the repository root) by tests/vm/fw_on_vcan.sh and
# tests/vm/hil.sh (make hil), so both run and judge the same case.
#
#   fw_vcan_init TICKS TICK_US [CAPTURE [RT_OPTIONS [EMU_PREFIX]]]
#     prints /init lines: /bin/omnileap-robot-emu --can vcan0,...,vcan4
#     --lockstep, then /bin/omnileap-fw on them (--startup-hold 5 --program
#     0:0.1 --ticks TICKS --tick-us TICK_US --no-overrun-safe RT_OPTIONS
#     --log-can /tmp/fw.log; RT_OPTIONS default --no-rt), its "VMRESULT fw"
#     and "VMLOG" frame counts; with CAPTURE, can-utils' candump -L records
#     vcan0..4 into CAPTURE during the run (a capture on the wire: both
#     sides, no T/R flags); EMU_PREFIX (e.g. "chrt -f 90") goes before the
#     emulator's command.
#   fw_vcan_check TEXT TICKS TICK_US
#     the checks on that console TEXT; returns 1 after one "FAIL: ..." line,
#     else prints the frame counts and returns 0.
#
# Why these options: 20 ms of wall time per 1 ms robot tick (TCG's first-use
# code translation makes stages take up to ~130 ms, so the stage overrun
# policy only counts; the actuator/IMU watchdogs and every other safe-state
# cause unchanged); lockstep (one model tick per command set), so TCG's
# slowness cannot starve the firmware of replies.

fw_vcan_init() {
  local ticks=$1 tick_us=$2 capture=${3:-} rt=${4:---no-rt} emu_prefix=${5:-}
  cat <<INIT
$emu_prefix /bin/omnileap-robot-emu --can vcan0,vcan1,vcan2,vcan3,vcan4 --lockstep > /tmp/emu.out 2>&1 &
emu=\$!
n=0; while ! grep -q '^ready' /tmp/emu.out && [ \$n -lt 300 ]; do sleep 0.1; n=\$((n + 1)); done
INIT
  [ -n "$capture" ] && echo "candump -L vcan0 vcan1 vcan2 vcan3 vcan4 > $capture 2>/tmp/candump.err & cd_pid=\$!; sleep 0.5"
  cat <<INIT
t0=\$(date +%s)
/bin/omnileap-fw --can vcan0,vcan1,vcan2,vcan3,vcan4 --startup-hold 5 --program 0:0.1 --ticks $ticks --tick-us $tick_us --no-overrun-safe $rt --log-can /tmp/fw.log
echo "VMRESULT fw \$? wall \$(( \$(date +%s) - t0 )) s"
sleep 0.5
INIT
  [ -n "$capture" ] && echo "kill \$cd_pid; wait \$cd_pid 2>/dev/null; echo \"VMLOG capture \$(wc -l < $capture) lines\"; cat /tmp/candump.err"
  cat <<INIT
kill \$emu; wait \$emu 2>/dev/null; cat /tmp/emu.out
echo "VMLOG lines \$(wc -l < /tmp/fw.log)"
for i in 0 1 2 3 4; do
  echo "VMLOG vcan\$i T \$(grep -c " vcan\$i .* T\$" /tmp/fw.log) R \$(grep -c " vcan\$i .* R\$" /tmp/fw.log) enter \$(grep -c " vcan\$i [0-9A-F]*#FFFFFFFFFFFFFFFC T\$" /tmp/fw.log)"
done
echo "VMLOG badlines \$(grep -v '^#' /tmp/fw.log | grep -cvE '^\([0-9]+\.[0-9]{6}\) vcan[0-4] [0-9A-F]{3,8}#[0-9A-F]* [TR]\$')"
INIT
}

# Checks: the firmware exits 0, never entered the safe state, ends in run
# mode with one jump started and landed; its candump-format log has, on each
# motor bus vcan0..3, exactly 3 commands per tick + 3 enter-motor-mode frames
# sent, and every reply (3 per bus per tick) and IMU frame (3 per tick on
# vcan4) received but those still in flight when the firmware stopped (the
# last tick's, and L more sets if the emulator ended L <= 5 ticks behind; L
# is the same on every bus; more would have tripped the 5-tick reply
# watchdog). Reported, not asserted: reply gaps and stage overruns.
fw_vcan_check() {
  local log=$1 ticks=$2 tick_us=$3 r0 lag i want
  _fw_fail() { echo "FAIL: $*"; return 1; }
  grep -qE '^VMRESULT fw 0 ' <<<"$log" || { _fw_fail "omnileap-fw in the VM did not exit 0"; return 1; }
  grep -q "safe state never" <<<"$log" || { _fw_fail "the firmware entered the safe state"; return 1; }
  grep -q "^omnileap-fw: --no-overrun-safe: " <<<"$log" || { _fw_fail "the firmware did not announce --no-overrun-safe"; return 1; }
  grep -qE "^omnileap-fw: $ticks ticks, mode run, .*jumps issued 1, started 1, landed 1;" <<<"$log" ||
    { _fw_fail "not $ticks ticks in run mode with exactly one jump started and landed"; return 1; }
  grep -q "^omnileap-fw: wall tick $tick_us us" <<<"$log" || { _fw_fail "the firmware did not announce its wall tick"; return 1; }
  grep -qE "^omnileap-robot-emu: [0-9]+ ticks, 12 of 12 motors in motor mode.*lockstep" <<<"$log" ||
    { _fw_fail "robot emulator summary (lockstep, 12 motors)"; return 1; }
  grep -q '^VMLOG badlines 0$' <<<"$log" || { _fw_fail "CAN log not in candump format"; return 1; }
  r0=$(sed -n 's/^VMLOG vcan0 T [0-9]* R \([0-9]*\) .*/\1/p' <<<"$log")
  [ -n "$r0" ] || { _fw_fail "no frame counts for vcan0"; return 1; }
  lag=$(( (3 * ticks - r0) / 3 ))
  [ $(( (3 * ticks - r0) % 3 )) -eq 0 ] && [ "$lag" -ge 0 ] && [ "$lag" -le 5 ] ||
    { _fw_fail "vcan0 received $r0 replies, not 3 x ($ticks - L) with 0 <= L <= 5"; return 1; }
  for i in 0 1 2 3; do
    want="VMLOG vcan$i T $((3 * ticks + 3)) R $((3 * (ticks - lag))) enter 3"
    grep -qx "$want" <<<"$log" || { _fw_fail "vcan$i: expected '$want', got '$(grep "^VMLOG vcan$i " <<<"$log")'"; return 1; }
  done
  want="VMLOG vcan4 T 0 R $((3 * (ticks - 1 - lag))) enter 0"
  grep -qx "$want" <<<"$log" || { _fw_fail "vcan4 (IMU): expected '$want', got '$(grep '^VMLOG vcan4 ' <<<"$log")'"; return 1; }
  echo "frames: vcan0..3 T $((3 * ticks + 3)) R $((3 * (ticks - lag))) each, vcan4 R $((3 * (ticks - 1 - lag))); nothing lost (emulator $lag tick(s) behind at the end)"
}
