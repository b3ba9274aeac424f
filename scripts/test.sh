#!/usr/bin/env bash
# Install what is missing, build, run the whole default test suite (label "long" excluded;
# pass -L long to run only the long studies).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd build
if [ $# -gt 0 ]; then
  ctest --output-on-failure "$@"
else
  ctest --output-on-failure -LE long -j 2
fi
