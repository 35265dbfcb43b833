#!/usr/bin/env python3
"""Per-stage instruction counts of the firmware (tests/bench/fw_tick
--per-stage-instr under callgrind: one dump per stage run; the "summary:"
lines of its output) -> the profile that omnileap-fw-sim --timing
--code-instr reads (lines 'stage NAME runs N max M mean X' and
'tick runs N max M mean X'), and a table on stdout."""
import sys


def main():
    if len(sys.argv) != 4 or sys.argv[1] in ("-h", "--help"):
        print("usage: stage_instr_summary.py CALLGRIND_SUMMARIES SEGMENTS_FILE PROFILE_TXT")
        return 0 if len(sys.argv) == 2 else 2
    cg, seg_path, out = sys.argv[1:]
    # One "summary: N" line per dump, in order; the program's final dump
    # (collection off: 0) comes last and has no segment line.
    counts = [int(l.split()[1]) for l in open(cg) if l.startswith("summary:")]
    segs = [l.split() for l in open(seg_path) if not l.startswith("#")]
    # A run cut short (killed under callgrind) has fewer dumps or segment
    # lines than it started: only its complete ticks are used.
    n = min(len(counts), len(segs))
    segs = [sg for sg in segs[:n] if len(sg) == 2]
    while segs and segs[-1][1] != "post":
        segs.pop()
    if not segs:
        print(f"stage_instr_summary: {len(counts)} dumps for {len(segs)} segments: no complete tick", file=sys.stderr)
        return 1
    by, ticks, order = {}, {}, []
    for n, (tick, name) in zip(counts, segs):
        if name not in by:
            by[name] = []
            order.append(name)
        by[name].append(n)
        ticks[tick] = ticks.get(tick, 0) + n
    tick_v = list(ticks.values())
    with open(out, "w") as f:
        f.write("# omnileap per-stage instruction profile: tests/bench/fw_tick --per-stage-instr under\n")
        f.write("# valgrind --tool=callgrind, one dump per stage run; read by omnileap-fw-sim --code-instr\n")
        print(f"  {'stage':10s} {'runs':>7s} {'mean':>10s} {'max':>9s}  instructions per stage run")
        for name in order:
            v = by[name]
            mean = sum(v) / len(v)
            print(f"  {name:10s} {len(v):7d} {mean:10.1f} {max(v):9d}")
            if name not in ("pre", "post"):
                f.write(f"stage {name} runs {len(v)} max {max(v)} mean {mean:.1f}\n")
        mean = sum(tick_v) / len(tick_v)
        print(f"  {'tick':10s} {len(tick_v):7d} {mean:10.1f} {max(tick_v):9d}  (pre + stages + post)")
        f.write(f"tick runs {len(tick_v)} max {max(tick_v)} mean {mean:.1f}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
