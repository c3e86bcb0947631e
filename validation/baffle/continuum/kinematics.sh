#!/usr/bin/env bash
# Regenerates validation/baffle/continuum/kinematics_table.md: the baffled drum's kinematics
# (layer thickness, surface speed, cut location) against every stored DEM run of validation/baffle,
# by the test that asserts them (tests/baffle/test_baffle_dem_kinematics.cpp). No solve: < 1 s.
# Usage (from the repository root): validation/baffle/continuum/kinematics.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
SEGFLOW_BAFFLE_KINEMATICS_TABLE="$here/kinematics_table.md" "$build/tests/baffle/baffle_tests" \
  --gtest_filter='BaffleDemKinematics.*'
