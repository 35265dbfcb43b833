#!/usr/bin/env bash
# Runs every test of the build and prints one closing line "N passed, N failed"
# ("sanitizers (...): N test programs clean, N with reports or failures (...)"
# for a --variant build).
#  - gtest binaries in build/test/<config>/ : each test case counts once
#    (skipped cases are reported separately and do not count as passed);
#  - the second configuration's binaries, with their config in the name;
#  - shell tests tests/scripts/*.sh : each script counts once; exit 77 = skipped.
# --variant SUFFIX runs the binaries of a variant build instead, whose
# folders carry the suffix (make SANITIZE=1: build/test/<config>+asan-ubsan).
# --jobs N (or OMNILEAP_TEST_JOBS) runs up to N tests at a time (default: the
# number of cores): each test writes its result line to a file of
# its own and the lines are printed in the fixed order below, so the output
# reads the same however the runs interleave. Every shell test works in its
# own mktemp folder, so two may run together.
set -u
config=mini_cheetah
second=""
variant=""
jobs=${OMNILEAP_TEST_JOBS:-$(nproc 2>/dev/null || echo 1)}
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config=$2; shift 2 ;;
    --second) second=$2; shift 2 ;;
    --variant) variant=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    *) echo "run_tests.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
cd "$(dirname "$0")/.." || exit 2
passed=0; failed=0; skipped=0
items_clean=0; items_bad=0  # test binaries and scripts: all passed / any failure
failures=()
log_dir=build/test-logs$variant
mkdir -p "$log_dir"
# The shell tests run the tools built from the check objects of this config.
export OMNILEAP_BIN="$PWD/build/test/$config$variant/bin"
export OMNILEAP_CONFIG="$config"
export OMNILEAP_VARIANT="$variant"
# Sanitizer reports name the source line; a UBSan finding stops the program.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

case "$jobs" in ''|*[!0-9]*|0) echo "run_tests.sh: --jobs $jobs: a number of tests at a time, 1 or more" >&2; exit 2 ;; esac
res_dir=$(mktemp -d) || exit 2
trap 'rm -rf "$res_dir"' EXIT

# Each test runs in the background and leaves, under $res_dir/<k>.:
#   out  the lines to print;  cnt  "passed failed skipped";  fail  failure entries.
run_gtest() { # run_gtest <binary> <label> <result prefix>
  local bin=$1 label=$2 res=$3 json="$log_dir/$2.json" log="$log_dir/$2.log"
  "$bin" --gtest_output=json:"$json" >"$log" 2>&1
  local rc=$?
  if [ ! -s "$json" ]; then
    printf '%-40s CRASHED (exit %s), see %s\n' "$label" "$rc" "$log" >"$res.out"
    echo "0 1 0" >"$res.cnt"; echo "$label (crashed)" >"$res.fail"; return
  fi
  local counts
  counts=$(python3 - "$json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
p = f = s = 0
names = []
for suite in d.get("testsuites", []):
    for t in suite.get("testsuite", []):
        if t.get("result") == "SKIPPED" or t.get("status") == "NOTRUN":
            s += 1
        elif t.get("failures"):
            f += 1; names.append(suite["name"] + "." + t["name"])
        else:
            p += 1
print(p, f, s, " ".join(names))
PY
)
  local p f s names
  read -r p f s names <<<"$counts"
  {
    printf '%-40s ' "$label"
    if [ "$f" -gt 0 ] || [ "$rc" -ne 0 ]; then
      echo "$p passed, $f FAILED, $s skipped: $names"
      [ "$f" -eq 0 ] && { f=1; names="exit $rc"; }
      echo "$label: $names" >"$res.fail"
    else
      echo "$p passed${s:+, $s skipped}" | sed 's/, 0 skipped//'
    fi
    if [ "$s" -gt 0 ]; then grep -h -A1 'Skipped' "$log" | grep -v '^--' | sed 's/^/    /' | head -6; fi
  } >"$res.out"
  echo "$p $f $s" >"$res.cnt"
}

run_script() { # run_script <script> <name> <result prefix>
  local t=$1 name=$2 res=$3 t0=$SECONDS
  bash "$t" >"$log_dir/$name.log" 2>&1
  local rc=$? secs=$((SECONDS - t0))
  {
    printf '%-40s ' "$name"
    # The time of the slow ones (a VM boot, a soak), so a budget can be read off.
    if [ $rc -eq 0 ]; then echo "passed$( [ $secs -ge 20 ] && echo " ($secs s)")"; echo "1 0 0" >"$res.cnt"
    elif [ $rc -eq 77 ]; then echo "skipped: $(tail -n 1 "$log_dir/$name.log")"; echo "0 0 1" >"$res.cnt"
    else echo "FAILED (exit $rc), see $log_dir/$name.log"; tail -n 5 "$log_dir/$name.log" | sed 's/^/    /'
      echo "0 1 0" >"$res.cnt"; echo "$name" >"$res.fail"; fi
  } >"$res.out"
}

# The plan, in print order: "head <text>", "gtest <binary> <label>", "script <file> <name>".
plan=()
plan+=("head == unit tests ($config$variant)")
for bin in build/test/"$config$variant"/*; do
  [ -x "$bin" ] && [ -f "$bin" ] || continue
  plan+=("gtest $bin $(basename "$bin")")
done
if [ -n "$second" ] && [ -d build/test/"$second$variant" ]; then
  plan+=("head == unit tests under the second configuration ($second$variant)")
  for bin in build/test/"$second$variant"/*; do
    [ -x "$bin" ] && [ -f "$bin" ] || continue
    plan+=("gtest $bin $(basename "$bin")@$second")
  done
fi
if compgen -G "tests/scripts/*.sh" >/dev/null; then
  plan+=("head == command-line and integration tests")
  for t in tests/scripts/*.sh; do plan+=("script $t $(basename "$t" .sh)"); done
fi

# Start up to $jobs tests; print every finished result that is next in order.
next=0 running=0
print_ready() {
  while [ "$next" -lt "${#plan[@]}" ]; do
    local item=${plan[$next]}
    if [ "${item%% *}" = head ]; then echo "${item#head }"
    elif [ -f "$res_dir/$next.cnt" ]; then
      cat "$res_dir/$next.out"
      local p f s
      read -r p f s <"$res_dir/$next.cnt"
      passed=$((passed + p)); failed=$((failed + f)); skipped=$((skipped + s))
      if [ "$f" -gt 0 ]; then items_bad=$((items_bad + 1)); elif [ "$p" -gt 0 ]; then items_clean=$((items_clean + 1)); fi
      [ -f "$res_dir/$next.fail" ] && mapfile -t -O "${#failures[@]}" failures <"$res_dir/$next.fail"
    else return; fi
    next=$((next + 1))
  done
}
for k in "${!plan[@]}"; do
  read -r kind path label <<<"${plan[$k]}"
  [ "$kind" = head ] && continue
  while [ "$running" -ge "$jobs" ]; do wait -n; running=$((running - 1)); print_ready; done
  if [ "$kind" = gtest ]; then run_gtest "$path" "$label" "$res_dir/$k" &
  else run_script "$path" "$label" "$res_dir/$k" & fi
  running=$((running + 1))
  print_ready
done
wait
print_ready
echo
[ ${#failures[@]} -gt 0 ] && { echo "failures:"; printf '  %s\n' "${failures[@]}"; }
[ "$skipped" -gt 0 ] && echo "skipped: $skipped (reasons above)"
if [ -n "$variant" ]; then
  # A variant run (the sanitizer suite in .ci/run beside make test) closes
  # with a line of its own form, so that a reader of the CI output that
  # counts the line "N passed, N failed" counts make test's only.
  echo "sanitizers ($config$variant): $items_clean test programs clean, $items_bad with reports or failures" \
    "($passed test cases ok, $failed not, $skipped skipped)"
else
  echo "$passed passed, $failed failed"
fi
[ "$failed" -eq 0 ]
