#!/usr/bin/env bash
# make hil: the HIL cases on SocketCAN vcan, in ONE QEMU VM (Debian's RT
# kernel, TCG; the recipe is tools/image/vm_lib.sh). Each case prints a line
# when it starts and one when it ends (passed/FAILED, with its figures); the
# last two lines are the time it took and "N passed, N failed".
#
#   bash tests/vm/hil.sh [--short] [--bin DIR] [--image DIR --image-emu FILE] [--help]
#
# The cases (in this order, one VM):
#   socketcan          the SocketCAN unit tests the host skips (SocketCan.* of
#                      tests/unit/can_bus but OpenWithoutSocketCan..., which needs
#                      a kernel without SocketCAN): every one must pass, none skip
#   fw_vcan            omnileap-fw against omnileap-robot-emu --lockstep on
#                      vcan0..4: start-up, stand, one jump (4000 ticks at a 20 ms
#                      wall tick; the checks of tests/vm/fw_on_vcan.sh), while
#                      can-utils' candump -L captures the wire
#   replay_fw          omnileap-replay fw of that run's own --log-can log: exact
#   replay_fw_tol      the same log, --tolerance
#   candump_fw         the candump -L capture (no header, no T/R flags) replayed
#                      into the firmware with --map vcan0=0,...: exact, or up to a
#                      tick right after one on which the firmware's own log shows
#                      replies read late (reported; the wire cannot show that)
#   candump_fw_tol     the same capture, --tolerance
#   replay_bus         omnileap-replay bus: the live log's firmware side onto
#                      vcan0..4 at its recorded timing (80 s) while candump -L
#                      counts what arrives; the wake-up lateness (max/mean/last)
#                      is reported, not asserted
#   bus_robot          omnileap-replay bus plays the stand golden's firmware side
#                      at its recorded 1 kHz timing into omnileap-replay robot: every
#                      frame arrives as recorded; the lateness is reported
#   replay_robot       omnileap-replay robot answers omnileap-fw on vcan0..4 with
#                      the stand golden (tests/data/replay/stand.log.xz, recorded
#                      on the host): every tick answered, 0 frames differed
#                      (unless the firmware read replies late: then reported)
#   canplayer_robot    can-utils' canplayer plays the stand golden's firmware side
#                      (its T lines) onto vcan0..4 into omnileap-replay robot: every
#                      frame arrives as recorded
# --short (make test): socketcan and bus_robot.
# --bin DIR: the static binaries omnileap-fw, omnileap-replay, can_bus_test
#   (linked from the check objects, so a log recorded in the VM replays
#   exactly) and omnileap-robot-emu (not with --short); default build/hil/bin,
#   where make hil links them (tests/vm/rules.mk).
# --image DIR --image-emu FILE (make hil): after the HIL VM, the robot image
#   of DIR (make image) boots in a VM of its own with FILE, the static
#   omnileap-robot-emu, in a test-only overlay: case image_boot, the check of
#   make image-boot (tools/image/boot_image.sh; output build/hil/image-boot/).
# Work files: build/hil/vm (build/hil/vm-short): the console log vm.log and,
# copied out of the VM, the live run's fw.log and cand.log.
# Exit 0 = every case passed, 1 = a case failed, 2 = usage, 77 = the VM
# cannot be prepared (qemu, busybox, can-utils or the kernel missing; the
# reason on the last line).
set -u
short=0
bin=build/hil/bin
image= image_emu=
while [ $# -gt 0 ]; do
  case "$1" in
    --short) short=1; shift ;;
    --bin) bin=${2:-}; [ -n "$bin" ] || { echo "hil.sh: --bin needs a directory" >&2; exit 2; }; shift 2 ;;
    --image) image=${2:-}; [ -n "$image" ] || { echo "hil.sh: --image needs a directory" >&2; exit 2; }; shift 2 ;;
    --image-emu) image_emu=${2:-}; [ -n "$image_emu" ] || { echo "hil.sh: --image-emu needs a file" >&2; exit 2; }; shift 2 ;;
    --help|-h) sed -n 2,51p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "hil.sh: unknown argument $1 (try --help)" >&2; exit 2 ;;
  esac
done
[ -z "$image" ] || [ -n "$image_emu" ] || { echo "hil.sh: --image needs --image-emu FILE (the static omnileap-robot-emu)" >&2; exit 2; }
[ -z "$image" ] || [ $short -eq 0 ] || { echo "hil.sh: --image is not part of --short" >&2; exit 2; }
cd "$(dirname "$0")/../.." || exit 2
. tools/image/vm_lib.sh
. tests/vm/fw_vcan_case.sh
t_start=$(date +%s)
w=build/hil/vm
[ $short -eq 1 ] && w=build/hil/vm-short

if [ $short -eq 1 ]; then
  cases=(socketcan bus_robot)
  vm_need_tools cpio xz
else
  cases=(socketcan fw_vcan replay_fw replay_fw_tol candump_fw candump_fw_tol replay_bus bus_robot replay_robot canplayer_robot)
  vm_need_tools cpio xz candump canplayer chrt ldd
fi
need_bins="omnileap-fw omnileap-replay can_bus_test"
[ $short -eq 1 ] || need_bins+=" omnileap-robot-emu"
for b in $need_bins; do
  [ -x "$bin/$b" ] || { echo "skipped: $bin/$b not built (make hil links it)"; exit 77; }
done
vm_fetch_kernel
mkdir -p "$w" || { echo "cannot create $w"; exit 1; }

# ---- the golden the robot cases answer with, and its run's options
golden=tests/data/replay/stand.log.xz
r=$w/initrd
vm_initrd_root "$r" || exit 1
mkdir -p "$r/data"
for b in $need_bins; do cp "$bin/$b" "$r/bin/" || exit 1; done
xz -dc "$golden" > "$r/data/stand.log" || { echo "cannot decompress $golden"; exit 1; }
g_ticks=$(awk '/^# command:/{for (i = 1; i <= NF; i++) if ($i == "--ticks") print $(i + 1)}' "$r/data/stand.log")
g_fw_frames=$(grep -c ' T$' "$r/data/stand.log")
[[ "$g_ticks" =~ ^[0-9]+$ ]] && grep -qx '# program: none' "$r/data/stand.log" ||
  { echo "$golden: expected a header with --ticks N and no program"; exit 1; }
[ $short -eq 1 ] || vm_add_dynamic "$r" candump canplayer chrt || exit 1

# ---- the cases: c_<name>_desc, c_<name>_init (its /init lines), c_<name>_check TEXT
# (its console lines; prints the summary, returns 1 on failure)
ticks=4000 tick_us=20000
vcans=vcan0,vcan1,vcan2,vcan3,vcan4
gmap="vcan0=sim0 vcan1=sim1 vcan2=sim2 vcan3=sim3 vcan4=sim4"
rc_of() { sed -n "s/^VMRESULT $1 \([0-9]*\).*/\1/p" <<<"$2" | head -1; }

ut_skip_here=SocketCan.OpenWithoutSocketCanNamesInterfaceAndCause  # needs a kernel without SocketCAN: runs on the host
c_socketcan_desc="the SocketCAN unit tests the host skips (can_bus_test SocketCan.*, but the one that needs a kernel without SocketCAN)"
c_socketcan_init() {
  # vcan0 and vcan2 up, vcan1 created and left down (the down-interface
  # case); VcanRemovedWhileOpenStopsTheBus deletes vcan2; then vcan0..4 up
  # for the cases that follow.
  vm_add_vcan 0 2
  sed "s/UT_SKIP_HERE/$ut_skip_here/" <<'INIT'
ip link add dev vcan1 type vcan
/bin/can_bus_test --gtest_color=no --gtest_filter='SocketCan.*-UT_SKIP_HERE' > /tmp/ut.out 2>&1; echo "VMRESULT socketcan $?"
grep -E '^\[ +(OK|FAILED|SKIPPED|PASSED) +\]' /tmp/ut.out; grep -A4 'Failure$' /tmp/ut.out | head -30
ip link del dev vcan2 2>/dev/null; ip link set up vcan1
INIT
  vm_add_vcan 2 3 4
}
c_socketcan_check() {
  local want n
  want=$(( $(grep -c '^TEST(SocketCan, ' tests/unit/can_bus/socketcan_test.cpp) - 1 ))
  n=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) tests\{0,1\}\..*/\1/p' <<<"$1")
  [ "$(rc_of socketcan "$1")" = 0 ] || { echo "can_bus_test exited $(rc_of socketcan "$1")"; return 1; }
  ! grep -q '^\[  SKIPPED ' <<<"$1" || { echo "skipped: $(grep '^\[  SKIPPED ' <<<"$1" | head -3 | tr '\n' ' ')"; return 1; }
  [ "${n:-0}" = "$want" ] || { echo "$n tests passed, $want in socketcan_test.cpp"; return 1; }
  echo "$n of $n SocketCan tests passed, 0 skipped ($ut_skip_here runs on the host)"
}

c_fw_vcan_desc="omnileap-fw vs omnileap-robot-emu --lockstep on vcan0..4: start-up, stand, one jump ($ticks ticks at $tick_us us), candump -L capturing"
# Priorities on the one vCPU: the robot side (omnileap-robot-emu,
# omnileap-replay robot) at SCHED_FIFO 90, the firmware at SCHED_FIFO 80
# (--cpu 0, not --no-rt), can-utils at normal priority. The robot side then
# answers a command set before the firmware's next tick starts, however slow
# TCG makes it (as a motor board answers within ~100 us), and nothing runs
# inside the firmware's tick, so a frame reaches it before its can_rx or
# after its can_tx: the order on the wire (the candump -L capture) is the
# order the firmware read in.
fw_rt="--cpu 0"
robot_prio="chrt -f 90"
c_fw_vcan_init() { fw_vcan_init "$ticks" "$tick_us" /tmp/cand.log "$fw_rt" "$robot_prio"; }
c_fw_vcan_check() {
  local s
  s=$(fw_vcan_check "$1" "$ticks" "$tick_us") || { echo "${s#FAIL: }"; return 1; }
  local cap
  cap=$(sed -n 's/^VMLOG capture \([0-9]*\) lines/\1/p' <<<"$1")
  [ "${cap:-0}" -gt 0 ] || { echo "candump -L captured nothing"; return 1; }
  echo "$(grep -E '^omnileap-fw: [0-9]+ ticks' <<<"$1" | cut -d';' -f1-2 | sed 's/^omnileap-fw: //'); $s; candump -L: $cap frames"
}

c_replay_fw_desc="omnileap-replay fw of the live run's --log-can log, exact"
c_replay_fw_init() { replay_fw_lines replay_fw "/tmp/fw.log"; }
c_replay_fw_check() { replay_check replay_fw "$1" "MATCH: $ticks ticks"; }
c_replay_fw_tol_desc="omnileap-replay fw of the live run's log, --tolerance"
c_replay_fw_tol_init() { replay_fw_lines replay_fw_tol "/tmp/fw.log --tolerance"; }
c_replay_fw_tol_check() { replay_check replay_fw_tol "$1" "within tolerance .*: $ticks ticks"; }
c_candump_fw_desc="omnileap-replay fw of the candump -L capture (--map vcan0=0,..., no T/R flags), exact"
cmap="--map vcan0=0,vcan1=1,vcan2=2,vcan3=3,vcan4=4 --program 0:0.1 --startup-hold 5"
c_candump_fw_init() { replay_fw_lines candump_fw "/tmp/cand.log $cmap"; }
c_candump_fw_check() { wire_check candump_fw "$1" "MATCH: $ticks ticks"; }
c_candump_fw_tol_desc="omnileap-replay fw of the candump -L capture, --tolerance"
c_candump_fw_tol_init() { replay_fw_lines candump_fw_tol "/tmp/cand.log $cmap --tolerance"; }
c_candump_fw_tol_check() { wire_check candump_fw_tol "$1" "within tolerance .*: $ticks ticks"; }
# The capture replays exactly, or up to a tick T that follows, within two
# ticks, one on which the firmware read fewer than a whole set of replies
# (its own log: a reply that TCG delivered after the firmware's can_rx). On
# the wire such a reply comes before the next burst, as if read on time:
# the capture cannot show it, and from there the comparison stops.
wire_check() { # NAME TEXT REGEX
  local v t g
  v=$(replay_check "$@") && { echo "$v"; return 0; }
  t=$(sed -n 's/^omnileap-replay fw: DIFFERENT at tick \([0-9]*\),.*/\1/p' <<<"$2")
  [ -n "$t" ] || { echo "$v"; return 1; }
  for g in $(sed -n 's/^VMLOG late //p' <<<"$2"); do
    if [ "$g" -le "$t" ] && [ "$g" -ge $((t - 2)) ]; then
      echo "matched through tick $((t - 1)); differs at tick $t after the firmware read replies late at tick $g (its log; $(wc -w <<<"$(sed -n 's/^VMLOG late //p' <<<"$2")") such ticks, TCG), which the wire cannot show"
      return 0
    fi
  done
  echo "$v (no late reply in the firmware's log near tick $t)"
  return 1
}
replay_fw_lines() { # NAME ARGS
  cat <<INIT
t0=\$(date +%s)
/bin/omnileap-replay fw $2 > /tmp/$1.out 2>&1; echo "VMRESULT $1 \$? wall \$(( \$(date +%s) - t0 )) s"
grep -E '^omnileap-replay' /tmp/$1.out | tail -n 4
echo "VMLOG late \$(awk '/^# tick /{if (t != "" && r < 15) printf "%s ", t; t = \$3; r = 0; next} / R\$/{r++}' /tmp/fw.log)"
INIT
}
replay_check() { # NAME TEXT REGEX: exit 0 and the result line
  local res
  res=$(grep -E '^omnileap-replay fw: (MATCH|within|DIFFERENT|first difference|beyond)' <<<"$2" | tail -1)
  [ "$(rc_of "$1" "$2")" = 0 ] || { echo "exit $(rc_of "$1" "$2"): ${res:-$(grep '^omnileap-replay' <<<"$2" | tail -1)}"; return 1; }
  grep -qE "^omnileap-replay fw: $3" <<<"$2" || { echo "expected '$3': $res"; return 1; }
  echo "${res#omnileap-replay fw: } (wall $(sed -n "s/^VMRESULT $1 0 wall //p" <<<"$2"))"
}

c_replay_bus_desc="omnileap-replay bus: the live log's firmware side onto vcan0..4 at its recorded timing, candump -L counting"
c_replay_bus_init() {
  cat <<INIT
candump -L vcan0 vcan1 vcan2 vcan3 vcan4 > /tmp/bus.cap 2>/tmp/candump.err & cd_pid=\$!; sleep 0.5
/bin/omnileap-replay bus /tmp/fw.log --can $vcans > /tmp/bus.out 2>&1; echo "VMRESULT replay_bus \$?"
sleep 0.5; kill \$cd_pid; wait \$cd_pid 2>/dev/null
cat /tmp/bus.out; echo "VMLOG bus capture \$(wc -l < /tmp/bus.cap) frames, \$(grep -c FFFFFFFFFFFFFFFC /tmp/bus.cap) enter"
echo "VMLOG bus in log \$(grep -c ' T\$' /tmp/fw.log)"
INIT
}
c_replay_bus_check() {
  local sent cap want
  want=$(sed -n 's/^VMLOG bus in log \([0-9]*\)/\1/p' <<<"$1")
  sent=$(sed -n 's/^omnileap-replay bus: \([0-9]*\) frames sent.*/\1/p' <<<"$1")
  cap=$(sed -n 's/^VMLOG bus capture \([0-9]*\) frames.*/\1/p' <<<"$1")
  [ "$(rc_of replay_bus "$1")" = 0 ] || { echo "exit $(rc_of replay_bus "$1"): $(grep '^omnileap-replay' <<<"$1" | tail -1)"; return 1; }
  [ -n "$want" ] && [ "$sent" = "$want" ] || { echo "$sent frames sent, the log has $want"; return 1; }
  grep -q ', 0 refused;' <<<"$1" || { echo "frames refused: $(grep '^omnileap-replay bus:' <<<"$1")"; return 1; }
  [ "$cap" = "$want" ] || { echo "candump -L saw $cap of the $want frames"; return 1; }
  echo "$sent frames sent, $cap seen by candump -L; $(grep -o 'lateness of .*' <<<"$1" | head -1)"
}

c_replay_robot_desc="omnileap-replay robot answers omnileap-fw on vcan0..4 with the stand golden ($g_ticks ticks at $tick_us us)"
c_replay_robot_init() { robot_lines replay_robot "$g_ticks"; }
c_replay_robot_check() { robot_check replay_robot "$1" "$g_ticks"; }
robot_lines() { # NAME FW_TICKS
  cat <<INIT
$robot_prio /bin/omnileap-replay robot /data/stand.log --can $vcans > /tmp/rr.out 2>&1 & rr=\$!
n=0; while ! grep -q '^ready' /tmp/rr.out && [ \$n -lt 300 ]; do sleep 0.1; n=\$((n + 1)); done
/bin/omnileap-fw --can $vcans --startup-hold 5 --ticks $2 --tick-us $tick_us --no-overrun-safe $fw_rt > /tmp/rfw.out 2>&1; echo "VMRESULT $1-fw \$?"
sleep 1; kill \$rr 2>/dev/null; wait \$rr; echo "VMRESULT $1 \$?"
grep -E '^omnileap-fw: [0-9]+ ticks|safe state:' /tmp/rfw.out; grep -E '^omnileap-replay' /tmp/rr.out
INIT
}
# Every recorded tick answered, the firmware in run mode without the safe
# state, and 0 of its frames different from the recording, unless the
# firmware read replies a tick late ("reply gaps": a tick of the firmware
# that TCG stretched past the next deadline runs the next one at once,
# before the replies are in): then the firmware and the recording part from
# that tick on (closed loop), and the count is reported, not failed.
robot_check() { # NAME TEXT FW_TICKS
  local res gaps diff
  res=$(grep '^omnileap-replay robot: ' <<<"$2")
  [ "$(rc_of "$1-fw" "$2")" = 0 ] || { echo "omnileap-fw exited $(rc_of "$1-fw" "$2"): $(grep -E 'safe state:|ticks, mode' <<<"$2" | head -2 | tr '\n' ' ')"; return 1; }
  grep -qE "^omnileap-fw: $3 ticks, mode run, .*safe state never" <<<"$2" || { echo "the firmware did not end in run mode without the safe state"; return 1; }
  grep -qE "^omnileap-replay robot: $3 of $g_ticks recorded ticks answered" <<<"$2" ||
    { echo "expected $3 of $g_ticks ticks answered: ${res#omnileap-replay robot: }"; return 1; }
  gaps=$(sed -n 's/^omnileap-fw: .*reply gaps \([0-9]*\).*/\1/p' <<<"$2")
  diff=$(sed -n 's/.* \([0-9]*\) differed from the recording.*/\1/p' <<<"$res")
  if [ "${diff:-x}" != 0 ]; then
    [ "${gaps:-0}" -gt 0 ] || { echo "${diff:-?} frames differed with no reply read late: ${res#omnileap-replay robot: }"; return 1; }
    echo "${res#omnileap-replay robot: }; not compared further: the firmware read replies late on $gaps tick(s) (TCG), from then on it and the recording part"
    return 0
  fi
  [ "$(rc_of "$1" "$2")" = 0 ] || { echo "omnileap-replay robot exited $(rc_of "$1" "$2"): ${res#omnileap-replay robot: }"; return 1; }
  echo "${res#omnileap-replay robot: }"
}

c_bus_robot_desc="omnileap-replay bus plays the stand golden's firmware side at its recorded 1 kHz timing onto vcan0..4 into omnileap-replay robot"
c_bus_robot_init() {
  cat <<INIT
/bin/omnileap-replay robot /data/stand.log --can $vcans > /tmp/br.out 2>&1 & rr=\$!
n=0; while ! grep -q '^ready' /tmp/br.out && [ \$n -lt 300 ]; do sleep 0.1; n=\$((n + 1)); done
/bin/omnileap-replay bus /data/stand.log --can $vcans > /tmp/bb.out 2>&1; echo "VMRESULT bus_robot-bus \$?"
sleep 1; kill \$rr 2>/dev/null; wait \$rr; echo "VMRESULT bus_robot \$?"
grep -h '^omnileap-replay' /tmp/bb.out /tmp/br.out
INIT
}
c_bus_robot_check() {
  local res bus
  res=$(grep '^omnileap-replay robot: ' <<<"$1")
  bus=$(grep '^omnileap-replay bus: ' <<<"$1")
  [ "$(rc_of bus_robot-bus "$1")" = 0 ] || { echo "omnileap-replay bus exited $(rc_of bus_robot-bus "$1"): $(grep '^omnileap-replay bus' <<<"$1" | tail -1)"; return 1; }
  grep -q "^omnileap-replay bus: $g_fw_frames frames sent (fw side.*, 0 refused" <<<"$1" || { echo "not the golden's $g_fw_frames frames sent: $bus"; return 1; }
  [ "$(rc_of bus_robot "$1")" = 0 ] || { echo "omnileap-replay robot exited $(rc_of bus_robot "$1"): ${res#omnileap-replay robot: }"; return 1; }
  grep -qE "^omnileap-replay robot: $g_ticks of $g_ticks recorded ticks answered .* $g_fw_frames frames from the firmware, 0 differed" <<<"$1" ||
    { echo "expected all $g_ticks ticks and $g_fw_frames frames, 0 differed: ${res#omnileap-replay robot: }"; return 1; }
  echo "$g_fw_frames frames sent, all received as recorded; $(grep -o 'lateness of .*' <<<"$bus")"
}

c_canplayer_robot_desc="canplayer plays the stand golden's firmware side (its T lines) onto vcan0..4 into omnileap-replay robot"
c_canplayer_robot_init() {
  cat <<INIT
grep ' T\$' /data/stand.log > /tmp/stand_fw.log
/bin/omnileap-replay robot /data/stand.log --can $vcans > /tmp/cr.out 2>&1 & rr=\$!
n=0; while ! grep -q '^ready' /tmp/cr.out && [ \$n -lt 300 ]; do sleep 0.1; n=\$((n + 1)); done
t0=\$(date +%s)
canplayer -I /tmp/stand_fw.log $gmap; echo "VMRESULT canplayer \$? wall \$(( \$(date +%s) - t0 )) s"
sleep 1; kill \$rr 2>/dev/null; wait \$rr; echo "VMRESULT canplayer_robot \$?"
grep -E '^omnileap-replay' /tmp/cr.out
INIT
}
c_canplayer_robot_check() {
  local res
  res=$(grep '^omnileap-replay robot: ' <<<"$1")
  [ "$(rc_of canplayer "$1")" = 0 ] || { echo "canplayer exited $(rc_of canplayer "$1")"; return 1; }
  [ "$(rc_of canplayer_robot "$1")" = 0 ] || { echo "omnileap-replay robot exited $(rc_of canplayer_robot "$1"): ${res#omnileap-replay robot: }"; return 1; }
  grep -qE "^omnileap-replay robot: $g_ticks of $g_ticks recorded ticks answered .* $g_fw_frames frames from the firmware, 0 differed" <<<"$1" ||
    { echo "expected all $g_ticks ticks and $g_fw_frames frames, 0 differed: ${res#omnileap-replay robot: }"; return 1; }
  echo "canplayer $(sed -n 's/^VMRESULT canplayer 0 //p' <<<"$1"); ${res#omnileap-replay robot: }"
}

# ---- /init: each case between "HILCASE begin NAME" and "HILCASE end NAME"
{
  vm_init_preamble
  # 16 MB socket receive buffers (the default holds a few hundred frames):
  # a receiver on the one vCPU that falls behind a 1 kHz sender (TCG) then
  # catches up instead of losing frames.
  echo 'echo 16777216 > /proc/sys/net/core/rmem_max; echo 16777216 > /proc/sys/net/core/rmem_default'
  echo 'echo "HILCASE up"'
  for c in "${cases[@]}"; do
    echo "echo 'HILCASE begin $c'"
    "c_${c}_init"
    echo "echo 'HILCASE end $c'"
  done
  echo 'echo "HILCASE done"'
  # The live run's two logs out through the console (gzip + base64), into $w/.
  [ $short -eq 1 ] || for f in fw.log cand.log; do
    echo "[ -f /tmp/$f ] && { echo 'HILFILE begin $f'; gzip -c /tmp/$f | base64; echo 'HILFILE end $f'; }"
  done
  echo 'poweroff -f'
} > "$r/init"
chmod +x "$r/init"
vm_pack "$r" "$w/initrd.gz" || exit 1

# ---- boot; the host judges each case as its end line arrives
passed=0 failed=0 cur= sect= t_case=0 k=0 up=0 file= got_files=
n_all=${#cases[@]}; [ -z "$image" ] || n_all=$((n_all + 1))
declare -A ended=()
since() { echo "$(( $(date +%s) - $1 )) s"; }
on_line() {
  local line=$1 desc verdict
  if [ -n "$file" ]; then
    if [ "$line" = "HILFILE end $file" ]; then
      base64 -d "$w/$file.b64" | gzip -dc > "$w/$file" && rm -f "$w/$file.b64" && got_files+=" $w/$file"
      file=
    else
      echo "$line" >> "$w/$file.b64"
    fi
    return 0
  fi
  case "$line" in
    "HILFILE begin "*) file=${line#HILFILE begin }; : > "$w/$file.b64" ;;
    "HILCASE up") up=1; echo "hil: VM up after $(since "$t_boot")" ;;
    "HILCASE begin "*)
      cur=${line#HILCASE begin }; sect=; t_case=$(date +%s); k=$((k + 1))
      desc=c_${cur}_desc
      echo "hil: [$k/$n_all] $cur: ${!desc} ..." ;;
    "HILCASE end "*)
      [ -n "$cur" ] || return 0
      if verdict=$("c_${cur}_check" "$sect"); then
        passed=$((passed + 1)); echo "hil: [$k/$n_all] $cur: passed ($(since "$t_case")): $verdict"
      else
        failed=$((failed + 1)); echo "hil: [$k/$n_all] $cur: FAILED ($(since "$t_case")): $verdict"
        grep -v '^\s*$' <<<"$sect" | tail -n 8 | sed 's/^/    /'
      fi
      ended[$cur]=1; cur= ;;
    *) [ -n "$cur" ] && sect+="$line"$'\n' ;;
  esac
  return 0
}
limit=1800; [ $short -eq 1 ] && limit=600
echo "hil: booting one VM (QEMU TCG, 1 vCPU, kernel $VM_KVER), ${#cases[@]} cases; console log $w/vm.log"
t_boot=$(date +%s)
# One vCPU: the firmware and the emulator (or replay) it waits for cannot be
# scheduled apart by a loaded host (with two, one vCPU thread descheduled
# for 100 ms while the other runs trips the firmware's 5-tick reply
# watchdog at a 20 ms wall tick); a stall of the whole VM only makes the
# firmware skip slots.
VM_SMP=1 VM_ON_LINE=on_line vm_boot "$w/initrd.gz" "$w/vm.log" "$limit"
vrc=$?
[ $up -eq 1 ] || echo "hil: the VM did not come up (QEMU exit $vrc); $(grep -m1 -iE 'panic|error' "$w/vm.log")"
for c in "${cases[@]}"; do
  [ -n "${ended[$c]:-}" ] && continue
  failed=$((failed + 1))
  echo "hil: $c: FAILED: did not finish (QEMU exit $vrc$( [ $vrc -eq 124 ] && echo ", the VM's ${limit} s limit")); log: $w/vm.log"
done
# The robot image (make image) in a VM of its own, after the HIL VM: its
# /init, the real-time set-up and the firmware through start-up, stand and
# one jump against the emulator on vcan (tools/image/boot_image.sh, the
# make image-boot check; ~3 min under TCG).
if [ -n "$image" ]; then
  k=$((k + 1)); t_case=$(date +%s)
  iw=build/hil/image-boot; mkdir -p "$iw"
  echo "hil: [$k/$n_all] image_boot: the robot image booted in its own VM (make image-boot), start-up, stand, one jump ..."
  if bash tools/image/boot_image.sh --image "$image" --emu "$image_emu" --work "$iw" > "$iw/boot.txt" 2>&1; then
    passed=$((passed + 1)); echo "hil: [$k/$n_all] image_boot: passed ($(since "$t_case")): $(grep -m1 'boot time:' "$iw/boot.txt" | sed 's/^image-boot: //')"
  else
    failed=$((failed + 1)); echo "hil: [$k/$n_all] image_boot: FAILED ($(since "$t_case")): $(tail -n 1 "$iw/boot.txt"); output: $iw/boot.txt"
  fi
fi
[ -n "$got_files" ] && echo "hil: the live run's logs (the firmware's --log-can, the candump -L capture):$got_files"
t_end=$(date +%s)
echo "hil: $((t_end - t_start)) s ($((t_boot - t_start)) s preparing, $((t_end - t_boot)) s in the VM)"
echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
