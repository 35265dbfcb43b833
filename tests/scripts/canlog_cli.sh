#!/usr/bin/env bash
# canlog command line: cat reproduces candump logs byte for byte (every frame
# kind), normalises non-canonical input to what can-utils' own log2asc reads
# the same way, decode prints hand-computed joint values, stats prints rates
# and gaps worked out by hand, and malformed lines give FILE:LINE:COL errors
# with a non-zero exit.
set -u
cd "$(dirname "$0")/../.." || exit 2
bin=${OMNILEAP_BIN:-build/bin}/canlog
[ -x "$bin" ] || make -s "$bin" >/dev/null || { echo "cannot build $bin"; exit 1; }
. tests/scripts/lib/checks.sh   # $tmp, $fail, check

# 1. Every frame kind candump -l writes, plus a DROPCOUNT comment line.
cat >"$tmp/all.log" <<'LOG'
(1436509052.249713) vcan0 044#2A366C2BBA
(1436509052.249714) vcan0 7FF#
(1436509052.249715) vcan0 000#0011223344556677
(1436509052.249716) vcan0 12345678#DEADBEEF
(1436509052.249717) vcan0 123#R
(1436509052.249718) vcan0 123#R7
(1436509052.249719) vcan0 1FFFFFFF#R8_9
(1436509052.249720) vcan0 2000000C#0030040000000087
(1436509052.249721) vcan0 123#1122334455667788_E
DROPCOUNT: dropped 2 CAN frame(s) on 'vcan0' socket (total drops 2)
(1436509052.249722123) vcan1 321#AB
(1436509052.249723) vcan1 321#AB T
(1436509052.249724) vcan1 321#AB R
LOG
check "cat reproduces every kind byte for byte" diff <("$bin" cat "$tmp/all.log") "$tmp/all.log"
check "cat from stdin" diff <("$bin" cat - <"$tmp/all.log") "$tmp/all.log"

# 2. Non-canonical input (lower case, '.' separators, lower-case r, CRLF):
# log2asc (can-utils) must read our canonical output exactly as it reads the input.
printf '(1436509052.249713) can0 0ab#de.ad.be.ef\r\n(1436509052.249714) can0 0ab#r3\n(1436509052.249715) can1 1abcdef0#01.02\n' >"$tmp/nc.log"
"$bin" cat "$tmp/nc.log" >"$tmp/nc_canon.log"
check "non-canonical input normalised" diff "$tmp/nc_canon.log" - <<'LOG'
(1436509052.249713) can0 0AB#DEADBEEF
(1436509052.249714) can0 0AB#R3
(1436509052.249715) can1 1ABCDEF0#0102
LOG
if command -v log2asc >/dev/null; then
  # log2asc does not read '.' separators or CR: feed it the same frames in
  # lower case without them, and compare with what it makes of our output.
  printf '(1436509052.249713) can0 0ab#deadbeef\n(1436509052.249714) can0 0ab#r3\n(1436509052.249715) can1 1abcdef0#0102\n' >"$tmp/nc_plain.log"
  log2asc -I "$tmp/nc_plain.log" can0 can1 >"$tmp/a.asc" 2>&1
  log2asc -I "$tmp/nc_canon.log" can0 can1 >"$tmp/b.asc" 2>&1
  check "log2asc reads our output like the original" diff "$tmp/a.asc" "$tmp/b.asc"
  check "log2asc saw three frames" test "$(grep -c 'Rx' "$tmp/b.asc")" -eq 3
  grep -v -e '^DROPCOUNT' -e '_[9A-F]$' -e '\.[0-9]\{9\})' "$tmp/all.log" | sed 's/ [TR]$//' >"$tmp/plain.log"
  check "log2asc accepts canlog cat output" bash -c "'$bin' cat '$tmp/plain.log' | log2asc vcan0 vcan1 >/dev/null"
else
  echo "skip log2asc checks (can-utils not installed)"
fi

# 3. Renaming like canplayer.
check "--map renames" diff <("$bin" cat --map can9=vcan1 --only-mapped --drop-comments "$tmp/all.log") - <<'LOG'
(1436509052.249722123) can9 321#AB
(1436509052.249723) can9 321#AB T
(1436509052.249724) can9 321#AB R
LOG

# 4. decode: FR_hip (bus 0 = can0, motor ID 2) with the Ben Katz ranges of
# the mini_cheetah config (P +-12.5, V +-65, KP 0-500, KD 0-5, T +-18):
#  command 8A 3C 7C 00 A3 19 99 54:
#   p  = 0x8A3C = 35388 -> 35388*25/65535 - 12.5  =  0.999657
#   v  = 0x7C0  = 1984  -> 1984*130/4095 - 65     = -2.015873
#   kp = 0x0A3  = 163   -> 163*500/4095           = 19.902320
#   kd = 0x199  = 409   -> 409*5/4095             =  0.499389
#   t  = 0x954  = 2388  -> 2388*36/4095 - 18      =  2.993407
#  reply 02 75 C2 93 A6 38 (motor 2):
#   p = 0x75C2 = 30146 -> -1.000038; v = 0x93A = 2362 -> 9.984127; t = 0x638 = 1592 -> -4.004396
cat >"$tmp/act.log" <<'LOG'
(1436509052.249713) can0 002#8A3C7C00A3199954
(1436509052.249813) can0 000#0275C293A638
(1436509052.249913) can3 003#FFFFFFFFFFFFFFFE
(1436509052.250013) can4 100#7FFC0000000000A5
LOG
if [ "${OMNILEAP_CONFIG:-$(cat build/bin/.config 2>/dev/null)}" = mini_cheetah ]; then
  "$bin" decode --csv "$tmp/act.log" >"$tmp/dec.csv"
  check "decode command row" grep -qx '1436509052.249713,can0,0,002,cmd,FR_hip,0.999657,-2.015873,19.902320,0.499389,2.993407,""' "$tmp/dec.csv"
  check "decode reply row" grep -qx '1436509052.249813,can0,0,000,reply,FR_hip,-1.000038,9.984127,,,-4.004396,""' "$tmp/dec.csv"
  check "decode special frame (RL_knee set zero)" grep -q '^1436509052.249913,can3,3,003,set_zero,RL_knee,' "$tmp/dec.csv"
  # IMU quaternion 7F FC 00.. = w 0x1FFF/8191 = 1, sequence 0xA5 = 165
  check "decode IMU quaternion" grep -q 'imu_quat,,,,,,,"seq=165 w=1.0000 x=0.0000 y=0.0000 z=0.0000"' "$tmp/dec.csv"
  check "decode table has the joint name" bash -c "'$bin' decode '$tmp/act.log' | grep -q 'cmd  *FR_hip  *0.9997'"
  # omnileap-fw's own logs name the buses sim0.. (--sim) and slcan0.. (--slcan):
  # decoded without --bus; an unknown name stays "other"; --bus still overrides.
  sed -e 's/ can0 / sim0 /' -e 's/ can3 / slcan3 /' "$tmp/act.log" >"$tmp/fw.log"
  "$bin" decode --csv "$tmp/fw.log" >"$tmp/fwdec.csv"
  check "decode sim0 = bus 0 by default" grep -q '^1436509052.249713,sim0,0,002,cmd,FR_hip,0.999657,' "$tmp/fwdec.csv"
  check "decode slcan3 = bus 3 by default" grep -q '^1436509052.249913,slcan3,3,003,set_zero,RL_knee,' "$tmp/fwdec.csv"
  sed -e 's/ can0 / xyz0 /' "$tmp/act.log" >"$tmp/other.log"
  check "decode unknown interface: other" bash -c "'$bin' decode --csv '$tmp/other.log' | grep -q '^1436509052.249713,xyz0,,002,other,'"
  check "decode --bus overrides a default name" bash -c "'$bin' decode --csv --bus sim0=1 '$tmp/fw.log' | grep -q '^1436509052.249713,sim0,1,002,cmd,FL_hip,'"
else
  echo "skip decode value checks (build/bin/canlog built for another config)"
fi

# 5. stats: ID 001 at 0, 1, 3 ms: 2 gaps in 3 ms = 666.67 Hz; gaps 1, 2 ms -> median 1.5.
printf '(0000000010.000000) can0 001#\n(0000000010.001000) can0 001#\n(0000000010.003000) can0 001#\n(0000000010.002000) can0 002#01\n' >"$tmp/st.log"
"$bin" stats "$tmp/st.log" >"$tmp/st.txt"
check "stats row for 001" grep -Eq '^can0 +001 +3 +666\.67 +1\.000 +1\.500 +2\.000$' "$tmp/st.txt"
check "stats totals" grep -q 'lines: 4 frames, 0 comments, 0 malformed' "$tmp/st.txt"

# 6. Malformed lines: FILE:LINE:COL error, reading goes on, exit 1; --stop-on-error stops.
printf '(1.000000) can0 001#01\n(1.000001) can0 001#0\n(1.000002) can0 001#02\n' >"$tmp/bad.log"
"$bin" cat "$tmp/bad.log" >"$tmp/out.log" 2>"$tmp/err.txt"; rc=$?
check "malformed line: exit 1" test "$rc" -eq 1
check "malformed line: file:line:col message" grep -q "^$tmp/bad.log:2:22: error: bad data" "$tmp/err.txt"
check "reading went on after the error" test "$(wc -l <"$tmp/out.log")" -eq 2
"$bin" cat --stop-on-error "$tmp/bad.log" >"$tmp/out2.log" 2>/dev/null; rc=$?
check "--stop-on-error stops" test "$rc" -eq 1 -a "$(wc -l <"$tmp/out2.log")" -eq 1

# 7. Constant memory: 1e6 lines (~48 MB) through a pipe use no more memory
# than 1000 lines, and come out unchanged.
gen() { awk -v n="$1" 'BEGIN{for(k=0;k<n;k++) printf "(%010d.%06d) can%d %03X#%016X\n", 1700000000+int(k/1000), k%1000000, k%4, k%2048, k}'; }
check "1e6 lines through a pipe unchanged" cmp -s <(gen 1000000) <(gen 1000000 | "$bin" cat -)
if [ -x /usr/bin/time ]; then
  small=$(gen 1000 | /usr/bin/time -f %M "$bin" cat - 2>&1 >/dev/null)
  large=$(gen 1000000 | /usr/bin/time -f %M "$bin" cat - 2>&1 >/dev/null)
  echo "max RSS: 1000 lines ${small} kB, 1e6 lines ${large} kB"
  check "max RSS does not grow with the file (< 1 MB more)" test $((large - small)) -lt 1024
fi

# 8. Usage errors.
"$bin" --help | grep -q '^usage: canlog'; check "--help" test $? -eq 0
"$bin" frobnicate x 2>/dev/null; check "unknown command: exit 2" test $? -eq 2
"$bin" cat "$tmp/missing.log" 2>"$tmp/e2.txt"; rc=$?
check "missing file: exit 2 with message" test "$rc" -eq 2 -a -s "$tmp/e2.txt"
"$bin" cat --map nonsense "$tmp/all.log" 2>/dev/null; check "bad --map: exit 2" test $? -eq 2
exit $fail
