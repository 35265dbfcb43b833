#!/usr/bin/env bash
# Builds the libFuzzer targets with clang++ (ASan + UBSan) straight from the
# driver sources and runs each for ~3 s from the seeded corpus (make fuzz-smoke).
set -u
cd "$(dirname "$0")/../.." || exit 2
if ! command -v clang++-14 >/dev/null && ! command -v clang++ >/dev/null; then
  echo "clang++ not installed: fuzz targets not built"
  exit 77
fi
make --no-print-directory -s fuzz-smoke
