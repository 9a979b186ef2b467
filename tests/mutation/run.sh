#!/usr/bin/env bash
# Mutation testing: tests/mutation/run.sh [--list] [--only ID[,ID]] [--resume] [--jobs N]
#                                        [--build-dir DIR]
# See docs/MUTATION.md. The work is done by mutate.py (python3, standard library only).
set -euo pipefail
exec python3 "$(dirname "${BASH_SOURCE[0]}")/mutate.py" "$@"
