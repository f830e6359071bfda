#!/usr/bin/env bash
# Set up (packages, configure, build) and run the whole test suite with ctest.
# Extra arguments go to ctest, e.g. scripts/test.sh -R Conformance
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/scripts/setup.sh"
build="${GRAPPLE_BUILD_DIR:-$repo/build}"
# Multi-process tests pick their own DDS domain and run id, so two run side by side.
exec ctest --test-dir "$build" --output-on-failure -j "${GRAPPLE_TEST_JOBS:-2}" --timeout 600 "$@"
