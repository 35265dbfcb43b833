#!/usr/bin/env bash
# The repository builds, tests and benches from a clone alone: no file may
# name a path outside it. Forbidden: personal and machine-specific absolute
# roots (the folders work, home, root, Users and mnt right under /), a
# sibling folder named shared one level up, and a relative path that climbs
# above the repository root (more "../" than the file is deep). System paths (/usr/include/eigen3,
# /dev/null, /proc, /sys, /tmp, /bin/bash, ...) are fine.
# Files: git ls-files in a git checkout, else every file outside build/.
# The scanner is first run on planted lines (each must be caught, each
# system path must pass), so a scanner that finds nothing fails the test.
set -u
cd "$(dirname "$0")/../.." || exit 2
fail=0

# The patterns are assembled from pieces so that this file does not match itself.
up='\.\.'
roots='work|home|root|Users|mnt'
abs_re="(^|[^A-Za-z0-9_.~-])/($roots)/"
shared_re="$up/shared([/\"' ]|$)"

# scan <file>...: prints "file:line: text" for each offending line; status 1 if any.
# Climbing out: a run of k "../" on a line of a file k - 1 or fewer folders deep.
scan() {
  local out
  out=$(grep -nIHE "$abs_re|$shared_re" -- "$@" 2>/dev/null
    awk '{ depth = gsub("/", "/", FILENAME) + 0; s = $0
           while (match(s, /(\.\.\/)+/)) {
             k = RLENGTH / 3
             if (k > depth) { print FILENAME ":" FNR ": climbs " k " levels from depth " depth ": " $0; break }
             s = substr(s, RSTART + RLENGTH) } }' "$@")
  [ -z "$out" ] && return 0
  echo "$out"
  return 1
}

# Self-check on planted lines.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/tree/a/b"
bad_lines=(
  "QP_GEN := /$(echo work)/shared/x.py"
  "see $(echo ..)/shared/notes/x.md"
  "cp build/x /$(echo home)/me/"
  "source /$(echo root)/.profile"
  "include $(echo ../../..)/elsewhere/x.mk"
)
good_lines=(
  "-isystem /usr/include/eigen3"
  "exec 2>/dev/null; cat /proc/self/status /sys/class/net/x; mktemp -p /tmp"
  "#!/bin/bash and /usr/bin/env"
  "cd \"\$(dirname \"\$0\")/$(echo ../..)\""
  "https://example.com/home/page and ./work/ and sub/home/x"
)
for i in "${!bad_lines[@]}"; do
  printf '%s\n' "${bad_lines[$i]}" >"$tmp/tree/a/b/bad$i.txt"
  (cd "$tmp/tree" && scan "a/b/bad$i.txt" >/dev/null) &&
    { echo "FAIL: scanner missed planted line: ${bad_lines[$i]}"; fail=1; }
done
for i in "${!good_lines[@]}"; do
  printf '%s\n' "${good_lines[$i]}" >"$tmp/tree/a/b/good$i.txt"
  out=$(cd "$tmp/tree" && scan "a/b/good$i.txt") ||
    { echo "FAIL: scanner flagged a system or in-repo path: $out"; fail=1; }
done

# The repository itself.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files)
else
  mapfile -t files < <(find . -path ./build -prune -o -path ./.git -prune -o -type f -print | sed 's|^\./||')
fi
[ ${#files[@]} -gt 10 ] || { echo "FAIL: only ${#files[@]} files to scan"; fail=1; }
if ! out=$(scan "${files[@]}"); then
  echo "FAIL: paths outside the repository:"
  echo "$out"
  fail=1
fi

[ $fail -eq 0 ] && echo "self_contained: ${#files[@]} files, no path outside the repository"
exit $fail
