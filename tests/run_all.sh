#!/usr/bin/env bash
# Builds the workspace and runs every test; exits non-zero when anything fails.
# Usage: tests/run_all.sh [extra colcon build arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
colcon build --event-handlers console_cohesion- "$@"
# colcon test exits 0 on failed tests: the result gate is colcon test-result.
colcon test --event-handlers console_direct+ --return-code-on-test-failure || true
colcon test-result --verbose
