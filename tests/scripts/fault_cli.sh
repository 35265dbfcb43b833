#!/usr/bin/env bash
# --fault SPEC on the command line of omnileap-fw-sim and omnileap-robot-emu:
# documented in --help, bad specs refused (exit 2, the message naming what
# is wrong), and two drills against the built-in model: a motor's replies
# dropped reaches the damped safe state 6 ticks later (the 5-tick reply
# watchdog + 1) naming the joint, IMU saturation in the same tick + 1, both
# with 0 out-of-limit command frames; the full table is tools/fault-drill.sh.
set -u
BIN=${OMNILEAP_BIN:-build/bin}/omnileap-fw-sim
EMU=${OMNILEAP_BIN:-build/bin}/omnileap-robot-emu
for b in "$BIN" "$EMU"; do
  [ -x "$b" ] || { echo "fault_cli: $b not built"; exit 1; }
done
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for b in "$BIN" "$EMU"; do
  out=$("$b" --help) || fail "$b --help"
  for w in --fault "drop:motor=J" "corrupt:bus=B" "imu:stop" "busoff:bus=B" "delay:motor=J,ms=D" "flood:bus=B" "at=TIME"; do
    grep -q -- "$w" <<<"$out" || fail "$b --help does not document $w"
  done
done
for spec in "dorp:motor=4" "drop:motor=12" "drop:motor=4,at=2.5" "corrupt:bus=1,rate=2" "imu:explode" "" "delay:motor=7"; do
  for b in "$BIN --sim" "$EMU --slcan-pty"; do
    # shellcheck disable=SC2086
    $b --ticks 10 --fault "$spec" >"$tmp/o" 2>"$tmp/e"; rc=$?
    [ $rc -eq 2 ] || fail "$b --fault '$spec' exited $rc, not 2"
    grep -q -- "--fault '$spec'" "$tmp/e" || { cat "$tmp/e"; fail "$b --fault '$spec': message does not quote the spec"; }
  done
done
"$BIN" --timing 10 --fault imu:nan >"$tmp/o" 2>"$tmp/e"; [ $? -eq 2 ] || fail "--timing --fault accepted"

drill() {
  "$BIN" --sim --fast --no-rt --program 0:0.15 --ticks 2600 --fault "$1" 2>&1 | grep "drill "
}
line=$(drill drop:motor=4,at=2.3s)
grep -q "fault at tick 2300 (phase STAND); safe state at tick 2306 (motor reply timeout (joint FL_hip) at tick 2306); first damped frame at tick 2306; out-of-limit frames 0 of 31200" <<<"$line" \
  || fail "drop drill: $line"
line=$(drill imu:saturate,at=2.3s)
grep -q "safe state at tick 2301 (IMU implausible.*first damped frame at tick 2301; out-of-limit frames 0 of" <<<"$line" \
  || fail "imu:saturate drill: $line"
# A fault with for= is cleared: drop for 3 ms stays inside the watchdog.
line=$(drill drop:motor=4,at=2.3s,for=3ms)
grep -q "safe state never; no damped frame; out-of-limit frames 0 of" <<<"$line" || fail "short drop drill: $line"
# The robot emulator applies its faults and says when they started (no firmware: never).
"$EMU" --slcan-pty --ticks 20 --fault imu:stop,at=5ms >"$tmp/o" 2>"$tmp/e" || { cat "$tmp/e"; fail "robot-emu --fault"; }
grep -q "fault imu:stop,at=5ms: never started" "$tmp/o" || { cat "$tmp/o"; fail "robot-emu fault summary"; }
echo "fault_cli: ok"
