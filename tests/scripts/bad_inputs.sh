#!/usr/bin/env bash
# Inputs that are not what a tool reads, refused with a message: qp-solve
# given a directory, and a 12-byte header "10000 10000" under a 256 MB
# address-space limit (refused from the sizes before anything is reserved,
# not a bad_alloc abort); canlog given a binary file (refused at the line of
# the first non-text byte, nothing copied), a file with no frame line, and
# timestamps that go back (a warning, with the line). omnileap-sim's JSON
# is valid JSON (no nan). omnileap-fw-sim --timing with more ticks than
# the memory holds is a message.
set -u
B=${OMNILEAP_BIN:-build/bin}
for t in qp-solve canlog omnileap-sim; do
  [ -x "$B/$t" ] || { echo "bad_inputs: $B/$t not built"; exit 1; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
# Under AddressSanitizer (make SANITIZE=1) no address-space limit is
# possible: the runtime reserves terabytes of shadow memory at start.
asan=; case ${OMNILEAP_VARIANT:-} in *asan*) asan=1 ;; esac
limit_as() { [ -n "$asan" ] || ulimit -v "$1"; }
check() { # check <label> <want rc> <stderr regex>  (uses $rc and $tmp/err)
  if [ "$rc" -ne "$2" ]; then echo "FAIL: $1: exit $rc, want $2: $(head -c 300 "$tmp/err")"; fail=1; return; fi
  [ -z "$3" ] || grep -Eq -- "$3" "$tmp/err" || { echo "FAIL: $1: stderr does not match /$3/: $(head -c 300 "$tmp/err")"; fail=1; }
}

mkdir "$tmp/dir"
"$B/qp-solve" "$tmp/dir" >"$tmp/out" 2>"$tmp/err"; rc=$?
check "qp-solve DIR" 2 "qp-solve: cannot read $tmp/dir: Is a directory"
printf '10000 10000\n' >"$tmp/huge.txt"
( limit_as 262144; exec "$B/qp-solve" "$tmp/huge.txt" ) >"$tmp/out" 2>"$tmp/err"; rc=$?
check "qp-solve 10000 10000 under 256 MB" 1 "huge.txt:1: size n=10000 m=10000 not supported \(n <= 24, m <= 48\)"
[ "$(cat "$tmp/out")" = parse_error ] || { echo "FAIL: qp-solve huge header printed '$(cat "$tmp/out")'"; fail=1; }

# canlog: binary bytes on line 3 (two comment lines first).
{ printf '# log\n# more\nab\x00\x01\x02cd\n'; head -c 512 /dev/zero; } >"$tmp/bin.log"
for sub in cat stats decode; do
  "$B/canlog" $sub "$tmp/bin.log" >"$tmp/out" 2>"$tmp/err"; rc=$?
  check "canlog $sub binary" 1 "bin.log:3:3: error: non-text byte 0x00: not a candump log"
done
"$B/canlog" cat "$tmp/bin.log" >"$tmp/out" 2>/dev/null
# Only the text comment lines before the binary line are copied.
[ "$(od -An -c "$tmp/out" | tr -s ' \n' ' ')" = "$(printf '# log\n# more\n' | od -An -c | tr -s ' \n' ' ')" ] ||
  { echo "FAIL: canlog cat copied more than the text before the binary bytes: $(od -c "$tmp/out" | head -3)"; fail=1; }
printf '# only comments\n# here\n' >"$tmp/none.log"
"$B/canlog" stats "$tmp/none.log" >"$tmp/out" 2>"$tmp/err"; rc=$?
check "canlog stats no frames" 1 "none.log: error: no frame lines"
: >"$tmp/empty.log"
"$B/canlog" cat "$tmp/empty.log" >"$tmp/out" 2>"$tmp/err"; rc=$?
check "canlog cat empty" 1 "empty.log: error: no frame lines"
printf '(5.000000) can0 001#00\n(1.000000) can0 001#00\n(1.001000) can0 001#00\n' >"$tmp/back.log"
"$B/canlog" stats "$tmp/back.log" >"$tmp/out" 2>"$tmp/err"; rc=$?
check "canlog stats backwards" 0 "back.log:2: warning: time goes back by 4000.000 ms"

"$B/omnileap-sim" --jump 30 0.12 --yaw 10 --no-plots --quiet --csv "$tmp/s.csv" --json "$tmp/s.json" >/dev/null 2>"$tmp/err"; rc=$?
check "omnileap-sim one jump" 0 ""
if command -v python3 >/dev/null; then
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1]), parse_constant=lambda c: sys.exit("non-JSON constant " + c)); assert len(d) == 1' "$tmp/s.json" ||
    { echo "FAIL: omnileap-sim JSON is not valid JSON"; fail=1; }
fi
grep -qi nan "$tmp/s.json" && { echo "FAIL: nan in the JSON"; fail=1; }

# omnileap-fw-sim --timing reserves its samples before the run: too many
# for a 1 GB address space is a message and exit 1, not a bad_alloc abort.
# Under ASan a failed allocation aborts in the runtime instead of throwing
# bad_alloc, so the message path cannot be reached there.
if [ -n "$asan" ]; then
  echo "bad_inputs: fw-sim --timing 1e8 under 1 GB not run: needs an address-space limit, which AddressSanitizer cannot run under"
elif [ -x "$B/omnileap-fw-sim" ]; then
  ( ulimit -v 1048576; exec "$B/omnileap-fw-sim" --timing 100000000 --no-rt ) >"$tmp/out" 2>"$tmp/err"; rc=$?
  check "fw-sim --timing 1e8 under 1 GB" 1 "omnileap-fw-sim: --timing 100000000: cannot reserve 10400 MB for the per-tick samples"
fi

[ $fail -eq 0 ] && echo "bad_inputs: every bad input refused with a message"
exit $fail
