#!/usr/bin/env bash
# Seeds the fuzz corpora with valid inputs of every kind: make_seeds.sh OUTDIR.
# Existing files (inputs libFuzzer found) are kept.
set -eu
out=${1:?usage: make_seeds.sh OUTDIR}
mkdir -p "$out"/{candump_line,actuator,imu,slcan}
n=0
seed() { # seed <target> <printf-format...>
  local t=$1; shift
  n=$((n + 1))
  printf "$@" >"$out/$t/seed$n"
}
# candump lines: every kind the parser accepts, and a multi-line chunk.
for l in '(1436509052.249713) vcan0 044#2A366C2BBA' '(1436509052.249713) can0 7FF#' \
         '(1436509052.249713) can1 12345678#DEADBEEF' '(1436509052.249713) can0 123#R7' \
         '(1436509052.249713) can0 1FFFFFFF#R8_9' '(1436509052.249713) can0 2000000C#0030040000000087' \
         '(1436509052.249713) can0 123#1122334455667788_E' '(1436509052.249713123) can0 123#11' \
         '(000.000100)  can0 123#11 T' '(1.000000) can0 0ab#de.ad.be.ef' 'DROPCOUNT: dropped 1 CAN frame(s)'; do
  seed candump_line '%s' "$l"
done
seed candump_line '(1.000000) can0 001#01\n# c\n(1.000001) can0 002#0203 R\n'
# actuator: [flags|dlc][id hi][id lo][8 data][5 doubles]
seed actuator '\x86\x00\x00\x02\x75\xC2\x93\xA6\x38\x00\x00'             # 6-byte reply
seed actuator '\x87\x00\x00\x01\x7F\xFF\x7F\xF7\xFF\x80\x00'             # 7-byte reply with vbus
seed actuator '\x08\x00\x02\x8A\x3C\x7C\x00\xA3\x19\x99\x54'             # command
seed actuator '\x08\x00\x01\xFF\xFF\xFF\xFF\xFF\xFF\xFF\xFC'             # special
seed actuator '\x08\x00\x01\x7F\xFF\x7F\xF0\x00\x00\x07\xFF%s' "$(head -c 40 /dev/zero | tr '\0' '\377')"  # NaN doubles
# imu: frames of [selector][dlc][8 data]
seed imu '\x00\x08\x7F\xFC\x00\x00\x00\x00\x00\x05\x01\x07\x40\x00\x80\x01\x00\x01\x05\x00\x02\x07\x00\x00\x00\x00\x03\xD5\x05\x00'
seed imu '\x01\x07\x00\x00\x00\x00\x00\x00\xFF\x00\x00\x08\x00\x01\xFF\xF0\x00\x00\x00\xFF\x00\x02\x07\x00\x00\x00\x00\x00\x00\xFF\x00'
# slcan: PDUs and streams
for l in 't1238112233445566778' 'T1234567881122334455667788' 'r1230' 'R123456785' 't12311122EA5F' 't0000'; do
  seed slcan '%s' "$l"
done
seed slcan 't1232AABB\rz\r\a\rF04\rV1013\rT0000000100\rxx\r'
