#!/usr/bin/env bash
# omnileap-replay fw on a golden log (a forward jump): the recording replays
# exactly; a one-bit change in one frame the firmware sent is found at that
# tick, bus and joint; a change in one motor reply makes the firmware's own
# output differ from then on; the same log without its header replays with
# --map/--tick, as a firmware-side log (T/R flags) and as a capture on the wire
# (no flags, replies stamped when they arrive); tolerance mode passes a
# perturbation of one quantisation step and stops at a large one.
set -u
cd "$(dirname "$0")/../.." || exit 2
bin=${OMNILEAP_BIN:-build/test/mini_cheetah/bin}/omnileap-replay
command -v xz >/dev/null || { echo "replay_fw: SKIP: xz not found (xz-utils)"; exit 77; }
. tests/scripts/lib/checks.sh   # $tmp, $fail, check
xz -dc tests/data/replay/jump_forward.log.xz > "$tmp/g.log"
run() { "$bin" fw "$@" > "$tmp/out" 2>&1; echo $? > "$tmp/rc"; }
rc() { [ "$(cat "$tmp/rc")" = "$1" ] || { tail -n 30 "$tmp/out"; return 1; }; }
has() { grep -qF -- "$1" "$tmp/out" || { tail -n 30 "$tmp/out"; return 1; }; }

# Edits one frame line: mutate.py LOG OUT TICK_MS BUS DIR KIND; prints the line number.
#   KIND bit: flip the lowest bit of the last data byte; reply: + 0x10 in the position's high
#   byte; lsb: +1 in the last data byte's low nibble (kept in range); big: q_ref high byte +0x40.
cat > "$tmp/mutate.py" <<'PY'
import sys
log, out, tick, bus, d, kind = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5], sys.argv[6]
count = int(sys.argv[7]) if len(sys.argv) > 7 else 1
lines = open(log).read().split("\n")
stamp = "(%010d.%06d)" % (tick // 1000, (tick % 1000) * 1000)
done, first = 0, None
for i, l in enumerate(lines):
    p = l.split()
    if len(p) == 4 and p[0] >= stamp and p[1] == "sim" + bus and p[3] == d and done < count:
        ident, data = p[2].split("#")
        b = bytearray.fromhex(data)
        if kind == "bit": b[-1] ^= 1
        elif kind == "reply": b[1] = (b[1] + 0x10) & 0xFF
        elif kind == "lsb": b[-1] = (b[-1] & 0xF0) | ((b[-1] & 0x0F) ^ 1)
        elif kind == "big": b[0] = (b[0] + 0x40) & 0xFF
        lines[i] = " ".join([p[0], p[1], ident + "#" + b.hex().upper(), p[3]])
        done += 1
        if first is None: first = i + 1
open(out, "w").write("\n".join(lines))
print(first)
PY

run "$tmp/g.log"
check "the recording replays bit-identically (exit 0)" eval 'rc 0 && has "MATCH: 3700 ticks"'

line=$(python3 "$tmp/mutate.py" "$tmp/g.log" "$tmp/bit.log" 2600 2 T bit)
run "$tmp/bit.log"
check "a one-bit change in a sent frame: exit 1 at tick 2600, bus 2, its log line" \
  eval 'rc 1 && has "first difference at tick 2600 (t = 2.600 s), bus 2 (sim2)" && has "recorded (line $line)" && has "<- differs"'
check "... naming the joint of that frame (bus 2 = the rear right leg)" eval 'has "DIFFERENT at tick 2600, bus 2, RR_"'

python3 "$tmp/mutate.py" "$tmp/g.log" "$tmp/reply.log" 2600 0 R reply > /dev/null
run "$tmp/reply.log"
check "a changed motor reply makes the firmware's output differ from that tick on" \
  eval 'rc 1 && grep -Eq "first difference at tick 26(0[0-9]|10) " "$tmp/out"'

# The same traffic as candump -L on the robot's interfaces: no header, no comments.
grep -v '^#' "$tmp/g.log" | sed 's/ sim\([0-4]\) / can\1 /' > "$tmp/plain.log"
run "$tmp/plain.log" --program 0:0.15 --dwell 0 --startup-hold 5
check "no header and no --map: refused with what to give (exit 1)" eval 'rc 1 && has "give --map"'
run "$tmp/plain.log" --map can0=0,can1=1,can2=2,can3=3,can4=4 --tick 1000 --program 0:0.15 --dwell 0 --startup-hold 5
check "no header, T/R flags, --map and --tick: replays exactly" eval 'rc 0 && has "MATCH: 3700 ticks" && has "plain-directed"'
# On the wire: no T/R flags, and each robot frame stamped when it arrived,
# 300 us after the commands of the tick before the one that read it.
python3 - "$tmp/plain.log" "$tmp/wire.log" <<'PY'
import sys
out = []
for l in open(sys.argv[1]).read().split("\n"):
    p = l.split()
    if len(p) != 4: continue
    s, u = p[0][1:-1].split(".")
    t = int(s) * 1000000 + int(u)
    if p[3] == "R" and t >= 700: t -= 700
    out.append((t, "(%010d.%06d) %s %s" % (t // 1000000, t % 1000000, p[1], p[2])))
out.sort(key=lambda x: x[0])
open(sys.argv[2], "w").write("\n".join(l for _, l in out) + "\n")
PY
run "$tmp/wire.log" --map can0=0,can1=1,can2=2,can3=3,can4=4 --program 0:0.15 --dwell 0 --startup-hold 5
check "no header, no T/R flags (a capture on the wire): replays exactly" eval 'rc 0 && has "MATCH: 3700 ticks" && has "plain-bus"'
# A stall on the wire: from 1 s on every frame 2.5 ms later (the firmware
# skipped two slots, as a loaded VM makes it): bursts are counted, not
# placed by their timestamps, so it still replays exactly.
awk '{ s = substr($1, 2, 10) + 0; u = substr($1, 13, 6) + 0; t = s * 1000000 + u; if (t >= 1000000) t += 2500;
       printf "(%010d.%06d) %s %s\n", int(t / 1000000), t % 1000000, $2, $3 }' "$tmp/wire.log" > "$tmp/stall.log"
run "$tmp/stall.log" --map can0=0,can1=1,can2=2,can3=3,can4=4 --program 0:0.15 --dwell 0 --startup-hold 5
check "... with a 2.5 ms stall in the capture (skipped slots): replays exactly" eval 'rc 0 && has "MATCH: 3700 ticks"'
# candump on five interfaces behind the traffic: each select round writes
# one frame per ready socket, so the buses interleave out of time order
# (here: round robin over the interfaces within every 60 lines); the stamps
# still give the order.
python3 - "$tmp/wire.log" "$tmp/rr.log" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")[:-1]
out = []
for c in range(0, len(lines), 60):
    q = {}
    for l in lines[c:c + 60]: q.setdefault(l.split()[1], []).append(l)
    while any(q.values()):
        for i in sorted(q):
            if q[i]: out.append(q[i].pop(0))
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
run "$tmp/rr.log" --map can0=0,can1=1,can2=2,can3=3,can4=4 --program 0:0.15 --dwell 0 --startup-hold 5
check "... written out of time order across the buses (candump on five sockets): replays exactly" eval 'rc 0 && has "MATCH: 3700 ticks"'

python3 "$tmp/mutate.py" "$tmp/g.log" "$tmp/lsb.log" 2600 1 T lsb 40 > /dev/null
run "$tmp/lsb.log"
check "one torque step changed in 40 frames: exact mode fails" eval 'rc 1'
run "$tmp/lsb.log" --tolerance
check "... tolerance mode passes, with the per-joint summary" \
  eval 'rc 0 && has "within tolerance" && grep -Eq "^  FL_(abad|hip|knee) " "$tmp/out"'
python3 "$tmp/mutate.py" "$tmp/g.log" "$tmp/big.log" 2600 1 T big > /dev/null
run "$tmp/big.log" --tolerance
check "a large q_ref change: tolerance mode stops there (exit 1, closed-loop divergence from that tick)" \
  eval 'rc 1 && has "first difference beyond tolerance at tick 2600" && has "from tick 2600 on the comparison no longer means anything"'
run "$tmp/big.log" --tol q_ref=20
check "... inside a wider --tol q_ref" eval 'rc 0'

run "$tmp/g.log" --tol bogus=1
check "bad usage exits 2" eval 'rc 2 && has "--tol"'
run
check "no mode... exit 2" eval 'rc 2'
"$bin" --help > "$tmp/out"
check "--help exits 0 and documents the modes" eval 'has "omnileap-replay fw LOG"'
exit $fail
