#!/usr/bin/env bash
# qp-gen: the benchmark files are byte-identical to the published instance
# files (SHA-256), the drawn parameters lie in their ranges with the expected
# means, every instance is a 12 x 20 problem qp-solve solves, the output is
# deterministic per seed, and --help / bad invocations behave.
set -u
dir=${OMNILEAP_BIN:-build/bin}
gen=$dir/qp-gen
solve=$dir/qp-solve
[ -x "$gen" ] || { echo "skipped: $gen not built (make build/bin/qp-gen)"; exit 77; }
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The two files the QP benchmark uses (tools/qp-gen/rules.mk has the same sums).
check_sum() { # check_sum <want> <qp-gen options...>
  local want=$1; shift
  local got
  got=$("$gen" "$@" --count 10000 --seed 20240601 | sha256sum | cut -d' ' -f1)
  [ "$got" = "$want" ] || { echo "FAIL: qp-gen $* gave sha256 $got, want $want"; fail=1; }
}
check_sum 08a264b677e578781df52740fd42d2a22dcb95ae4001331aeccc2688bd8e5b88
check_sum 550ff6d6db56fe26dddfe8226513498185927f24c0e3afb5b4ca4d79e28265fe --mode traj

# Parameters of 4000 iid instances: each within its range, each mean within
# 4 standard errors of the range's middle (uniform draws), c > 0.
"$gen" --count 4000 --seed 3 --out "$tmp/iid.txt" --meta "$tmp/iid.meta" || { echo "FAIL: qp-gen exit $?"; fail=1; }
awk 'BEGIN { split("0.19 -0.11 -0.28 0.19 0.11 -0.28 -0.19 -0.11 -0.28 -0.19 0.11 -0.28", nom, " ");
             for (i = 1; i <= 12; i++) { lo[i] = nom[i] - 0.03; hi[i] = nom[i] + 0.03 }
             lo[13] = lo[14] = lo[16] = lo[17] = lo[18] = -20; hi[13] = hi[14] = hi[16] = hi[17] = hi[18] = 20;
             lo[15] = 10; hi[15] = 40 }
  /^#/ { next }
  { n++; if (NF != 20 || $1 != n - 1) { print "meta line " NR ": " NF " fields, idx " $1; bad = 1 }
    for (i = 1; i <= 18; i++) { v = $(i + 1); s[i] += v;
      if (v < lo[i] || v > hi[i]) { print "meta line " NR " parameter " i " = " v " outside [" lo[i] ", " hi[i] "]"; bad = 1 } }
    if ($20 <= 0) { print "meta line " NR ": c = " $20; bad = 1 } }
  END { if (n != 4000) { print n " meta lines"; bad = 1 }
    for (i = 1; i <= 18; i++) { mid = (lo[i] + hi[i]) / 2; se = (hi[i] - lo[i]) / sqrt(12 * n);
      if ((s[i] / n - mid) > 4 * se || (mid - s[i] / n) > 4 * se) { print "parameter " i " mean " s[i] / n ", want " mid " +- " 4 * se; bad = 1 } }
    exit bad }' "$tmp/iid.meta" || { echo "FAIL: drawn parameters"; fail=1; }
# Every line: n = 12, m = 20, 438 fields; the rows and bounds of the model.
awk '{ if (NF != 438 || $1 != 12 || $2 != 20) { print "line " NR ": " NF " fields, n " $1 " m " $2; bad = 1; exit }
       # row 4 (foot FR, fz): A = e_3, 5 <= fz <= 250; row 0: fx - 0.5 fz <= 0
       a = 2 + 144 + 12; if ($(a + 4 * 12 + 3) != 1 || $(a + 1) != 1 || $(a + 3) != -0.5) { print "line " NR ": A"; bad = 1 }
       l = a + 240; if ($(l + 5) != 5 || $(l + 20 + 5) != 250 || $(l + 1) != "-inf" || $(l + 20 + 2) != "inf") { print "line " NR ": bounds"; bad = 1 } }
     END { exit bad }' "$tmp/iid.txt" || { echo "FAIL: instance layout"; fail=1; }

# qp-solve solves every instance.
if [ -x "$solve" ]; then
  "$solve" "$tmp/iid.txt" >"$tmp/iid.out" || { echo "FAIL: qp-solve exit $?"; fail=1; }
  n_opt=$(grep -c '^optimal ' "$tmp/iid.out")
  [ "$n_opt" -eq 4000 ] || { echo "FAIL: $n_opt of 4000 optimal"; fail=1; }
else
  echo "note: $solve not built, solve check not run"
fi

# Deterministic per seed, different across seeds; traj instances are close.
[ "$("$gen" --count 50 --seed 9 | sha256sum)" = "$("$gen" --count 50 --seed 9 | sha256sum)" ] || { echo "FAIL: not deterministic"; fail=1; }
[ "$("$gen" --count 50 --seed 9 | sha256sum)" != "$("$gen" --count 50 --seed 10 | sha256sum)" ] || { echo "FAIL: seed ignored"; fail=1; }
"$gen" --mode traj --count 2 --seed 4 --meta "$tmp/traj.meta" >/dev/null
awk '!/^#/ { for (i = 2; i <= 19; i++) v[NR, i] = $i; last = NR }
     END { for (i = 2; i <= 19; i++) { d = v[last, i] - v[last - 1, i]; if (d < 0) d = -d;
             if (d > 1.0) { print "traj parameter " i " jumps by " d " in 1 ms"; bad = 1 } } exit bad }' "$tmp/traj.meta" ||
  { echo "FAIL: trajectory not smooth"; fail=1; }

"$gen" --help | grep -q '^usage: qp-gen' || { echo "FAIL: --help"; fail=1; }
for bad in "--mode walk" "--count -1" "--seed x" "--no-such-option" "--out"; do
  # shellcheck disable=SC2086
  "$gen" $bad >/dev/null 2>&1; rc=$?
  [ $rc -eq 2 ] || { echo "FAIL: qp-gen $bad exit $rc, want 2"; fail=1; }
done
"$gen" --count 1 --out "$tmp/no/such/dir/x.txt" 2>/dev/null; rc=$?
[ $rc -eq 1 ] || { echo "FAIL: unwritable --out exit $rc, want 1"; fail=1; }

[ $fail -eq 0 ] && echo "qp_gen_cli: all checks passed"
exit $fail
