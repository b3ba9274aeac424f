#!/usr/bin/env bash
# The main job: install what is missing, build, run the verification pipeline on the default cases.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
build/mesowall verify --quick --out results "$@"
