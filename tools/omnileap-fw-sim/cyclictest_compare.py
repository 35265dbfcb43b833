#!/usr/bin/env python3
"""cyclictest's wake-up latency (its -q -h output: histogram, overflows, max)
beside the timing check's own (omnileap-fw-sim --timing --json: machine.wakeup),
median / p99 / max in microseconds, on one line."""
import json
import sys


def main():
    if len(sys.argv) != 3 or sys.argv[1] in ("-h", "--help"):
        print("usage: cyclictest_compare.py CYCLICTEST_OUTPUT TIMING_JSON")
        return 0 if len(sys.argv) == 2 else 2
    hist, over, mx = [], 0, None
    for line in open(sys.argv[1]):
        p = line.split()
        if len(p) == 2 and p[0].isdigit():
            hist.append((int(p[0]), int(p[1])))
        elif line.startswith("# Histogram Overflows:"):
            over = int(p[3])
        elif line.startswith("# Max Latencies:"):
            mx = int(p[3])
    n = sum(c for _, c in hist) + over
    if n == 0 or mx is None:
        print(f"cyclictest_compare: no histogram in {sys.argv[1]}", file=sys.stderr)
        return 1

    def q(f):
        k, acc = f * n, 0
        for us, c in hist:
            acc += c
            if acc >= k:
                return us
        return mx

    w = json.load(open(sys.argv[2]))["machine"]["wakeup"]
    print("wake-up latency, median / p99 / max (us): cyclictest %d / %d / %d over %d loops; "
          "the timing check's own %.1f / %.1f / %.1f over %d ticks"
          % (q(.5), q(.99), mx, n, w["median_ns"] / 1e3, w["p99_ns"] / 1e3, w["max_ns"] / 1e3, w["samples"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
