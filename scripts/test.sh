#!/usr/bin/env bash
# Install what is missing, build, run the whole default test suite (label "long" excluded;
# label "gap" = goals not met yet, see README; pass -L long or -L gap to run those).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd build
if [ $# -gt 0 ]; then
  ctest --output-on-failure "$@"
else
  ctest --output-on-failure -LE "long|gap" -j 2 --timeout 900
fi
