#!/usr/bin/env bash
# Every host test again under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/../.."
cmake --preset host-asan >/dev/null
cmake --build --preset host-asan
ctest --preset host-asan
