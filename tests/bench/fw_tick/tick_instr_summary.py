#!/usr/bin/env python3
"""Per-tick instruction counts of the firmware (tests/bench/fw_tick under
callgrind, one dump per tick; the "summary:" lines of its output) -> median, p99, max
overall and per phase, printed as a table and written as a bench part
(build/bench/parts/*.json, merged by run_bench.sh into firmware.json)."""
import json
import sys


def main():
    if len(sys.argv) != 4 or sys.argv[1] in ("-h", "--help"):
        print("usage: tick_instr_summary.py CALLGRIND_OUT PHASES_FILE PART_JSON")
        return 0 if len(sys.argv) == 2 else 2
    cg, phases_path, part = sys.argv[1:]
    # Each dump has one "summary: N" line (the events since the previous dump);
    # dump 0 is the program's end (collection off: 0) and comes last.
    counts = [int(l.split()[1]) for l in open(cg) if l.startswith("summary:")]
    phases = [l.split()[1] for l in open(phases_path) if not l.startswith("#")]
    ticks = counts[: len(phases)]
    if len(ticks) != len(phases) or not ticks:
        print(f"tick_instr_summary: {len(counts)} dumps for {len(phases)} ticks", file=sys.stderr)
        return 1

    def q(v, p):
        v = sorted(v)
        return v[min(len(v) - 1, int(p * (len(v) - 1) + 0.5))]

    by = {}
    for n, ph in zip(ticks, phases):
        by.setdefault(ph, []).append(n)
    worst = max(range(len(ticks)), key=lambda i: ticks[i])
    print(f"  {'phase':10s} {'ticks':>7s} {'min':>9s} {'median':>9s} {'p99':>9s} {'max':>9s}  instructions per firmware tick")
    for ph, v in sorted(by.items(), key=lambda kv: -max(kv[1])):
        print(f"  {ph:10s} {len(v):7d} {min(v):9d} {q(v, .5):9d} {q(v, .99):9d} {max(v):9d}")
    print(f"  {'all':10s} {len(ticks):7d} {min(ticks):9d} {q(ticks, .5):9d} {q(ticks, .99):9d} {ticks[worst]:9d}"
          f"  (max at tick {worst}, {phases[worst]})")
    values = {"tick_instructions_median": q(ticks, .5), "tick_instructions_p99": q(ticks, .99),
              "tick_instructions_max": ticks[worst], "tick_instructions_ticks": len(ticks)}
    for ph, v in by.items():
        values[f"tick_instructions_max_{ph.lower()}"] = max(v)
    values["tick_instructions_max_phase"] = phases[worst]
    json.dump({"file": "firmware", "stages": {}, "values": values}, open(part, "w"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
