# Sourced (not run) by the command-line tests in tests/scripts/: a scratch
# folder $tmp removed at exit, the failure flag $fail (the script's exit
# status: `exit $fail`), and
#   check <description> <command...>   "ok   <description>" when the command
#                                      succeeds, else "FAIL <description>"
#                                      and fail=1.
# Two tests may run at once (tests/run_tests.sh --jobs), so each gets its own
# $tmp.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() {
  local what=$1; shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; fail=1; fi
}
