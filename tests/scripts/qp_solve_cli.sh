#!/usr/bin/env bash
# qp-solve on small problems solved by hand, a malformed line, an unsupported
# size, comments and blank lines, --help and bad invocations.
set -u
bin=${OMNILEAP_BIN:-build/bin}/qp-solve
[ -x "$bin" ] || { echo "skipped: $bin not built (make build/bin/qp-solve)"; exit 77; }
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# expect_line <actual line> <status> <objective> <x...>: numbers within 1e-12 (relative to 1).
expect_line() {
  local got=$1; shift
  if ! awk -v got="$got" -v want="$*" 'BEGIN {
      ng = split(got, g, " "); nw = split(want, w, " ");
      if (ng != nw || g[1] != w[1]) exit 1;
      for (i = 2; i <= nw; i++) { d = g[i] - w[i]; if (d < 0) d = -d; a = w[i] < 0 ? -w[i] : w[i];
        if (d > 1e-12 * (1 + a)) exit 1 }
      exit 0 }'; then
    echo "FAIL: got '$got', want '$*'"; fail=1
  fi
}

cat > "$tmp/p.txt" <<'P'
# 1-D: min 1/2 x^2 - 3x s.t. x <= 1  ->  x = 1, objective 1/2 - 3
1 1  1  -3  1  -inf  1

# 2-D: min 1/2 |x|^2 s.t. x1 + x2 >= 2, x1 - x2 = 0  ->  x = (1, 1), objective 1
2 2  1 0 0 1  0 0  1 1 1 -1  2 0  inf 0
# 2-D box: min x1^2 + x2^2 - 2 x1 - 8 x2, 0 <= x <= 2: free optimum (1, 4),
# x2 clipped -> (1, 2), objective 1 + 4 - 2 - 16 = -13
2 2  2 0 0 2  -2 -8  1 0 0 1  0 0  2 2
# x >= 3 and x <= 0
1 2  1  0  1 1  3 -inf  inf 0
# lb > ub is malformed input for the solver
1 1  1  0  1  2  1
this line is not a problem
# 13 variables, no rows (runs in a padded capacity): x = 1, objective -13/2
13 0  1 0 0 0 0 0 0 0 0 0 0 0 0  0 1 0 0 0 0 0 0 0 0 0 0 0  0 0 1 0 0 0 0 0 0 0 0 0 0  0 0 0 1 0 0 0 0 0 0 0 0 0  0 0 0 0 1 0 0 0 0 0 0 0 0  0 0 0 0 0 1 0 0 0 0 0 0 0  0 0 0 0 0 0 1 0 0 0 0 0 0  0 0 0 0 0 0 0 1 0 0 0 0 0  0 0 0 0 0 0 0 0 1 0 0 0 0  0 0 0 0 0 0 0 0 0 1 0 0 0  0 0 0 0 0 0 0 0 0 0 1 0 0  0 0 0 0 0 0 0 0 0 0 0 1 0  0 0 0 0 0 0 0 0 0 0 0 0 1  -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1 -1
1 1  1  0  1  0
P
"$bin" "$tmp/p.txt" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 1 ] || { echo "FAIL: exit $rc with a malformed line, want 1"; fail=1; }
mapfile -t L <"$tmp/out"
[ ${#L[@]} -eq 8 ] || { echo "FAIL: ${#L[@]} output lines, want 8"; cat "$tmp/out"; fail=1; }
expect_line "${L[0]:-}" optimal -2.5 1
expect_line "${L[1]:-}" optimal 1 1 1
expect_line "${L[2]:-}" optimal -13 1 2
expect_line "${L[3]:-}" infeasible 0 0
expect_line "${L[4]:-}" bad_input 0 0
expect_line "${L[5]:-}" parse_error
expect_line "${L[6]:-}" optimal -6.5 1 1 1 1 1 1 1 1 1 1 1 1 1
expect_line "${L[7]:-}" parse_error
grep -q ':13: bad n' "$tmp/err" || { echo "FAIL: no line-13 message:"; cat "$tmp/err"; fail=1; }
grep -q ':16: expected 5 numbers' "$tmp/err" || { echo "FAIL: no line-16 count message:"; cat "$tmp/err"; fail=1; }

# Standard input; exact binary fractions print exactly.
out=$(echo "1 0 4 -1" | "$bin")
[ "$out" = "optimal -0.125 0.25" ] || { echo "FAIL: stdin x = 1/4 gave '$out'"; fail=1; }
# %.17g: 17 significant digits, so the numbers read back as the same doubles (x = 1/3).
out=$(echo "1 0 3 -1" | "$bin")
[[ "$out" =~ ^optimal\ -0\.1666666666666666[0-9]\ 0\.333333333333333[0-9]{2}$ ]] ||
  { echo "FAIL: stdin x = 1/3 gave '$out'"; fail=1; }

# Unsupported size: message, non-zero exit.
awk 'BEGIN { n = 30; printf "%d 0", n; for (i = 0; i < n * n; i++) printf " %d", i % (n + 1) == 0; for (i = 0; i < n; i++) printf " 0"; print "" }' |
  "$bin" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 1 ] && grep -q 'not supported' "$tmp/err" || { echo "FAIL: n=30 gave exit $rc: $(cat "$tmp/err")"; fail=1; }

"$bin" --help | grep -q '^usage: qp-solve' || { echo "FAIL: --help"; fail=1; }
"$bin" --no-such-option </dev/null 2>/dev/null; [ $? -eq 2 ] || { echo "FAIL: unknown option must exit 2"; fail=1; }
"$bin" "$tmp/missing.txt" 2>/dev/null; [ $? -eq 2 ] || { echo "FAIL: missing file must exit 2"; fail=1; }
# Iteration limit: three rows to add, one change allowed.
out=$(echo "3 3  1 0 0 0 1 0 0 0 1  -1 -1 -1  1 0 0 0 1 0 0 0 1  -inf -inf -inf  0 0 0" | "$bin" --max-iter 1)
[ "${out%% *}" = iteration_limit ] || { echo "FAIL: --max-iter 1 gave '$out'"; fail=1; }

# --warm on a smooth trajectory (each problem warm-started from the previous
# answer) prints the answers of the cold solves: statuses equal, numbers
# within 1e-9 (relative to 1 + |value|).
gen=${OMNILEAP_BIN:-build/bin}/qp-gen
if [ -x "$gen" ] && "$gen" --mode traj --count 300 --seed 5 --out "$tmp/traj.txt"; then
  "$bin" "$tmp/traj.txt" >"$tmp/cold.out" && "$bin" --warm "$tmp/traj.txt" >"$tmp/warm.out" ||
    { echo "FAIL: qp-solve on the trajectory file"; fail=1; }
  [ "$(wc -l <"$tmp/warm.out")" -eq 300 ] || { echo "FAIL: --warm gave $(wc -l <"$tmp/warm.out") lines, want 300"; fail=1; }
  paste -d '|' "$tmp/cold.out" "$tmp/warm.out" | awk -F'|' '{
      nc = split($1, c, " "); nw = split($2, w, " ");
      if (nc != nw || c[1] != w[1] || c[1] != "optimal") { print "line " NR ": " c[1] " vs " w[1]; bad = 1; next }
      for (i = 2; i <= nc; i++) { d = c[i] - w[i]; if (d < 0) d = -d; a = c[i] < 0 ? -c[i] : c[i];
        if (d > 1e-9 * (1 + a)) { print "line " NR " field " i ": " c[i] " vs " w[i]; bad = 1 } }
    } END { exit bad }' || { echo "FAIL: --warm answers differ from the cold ones"; fail=1; }
else
  echo "FAIL: $gen missing or failed: no trajectory for the --warm check"; fail=1
fi
"$bin" --warm --max-iter 5 </dev/null || { echo "FAIL: --warm with empty input"; fail=1; }

[ $fail -eq 0 ] && echo "qp_solve_cli: all checks passed"
exit $fail
