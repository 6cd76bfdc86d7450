#!/bin/sh
# Makes the race's Python venv with Mitsuba 3 from PyPI (a peer for measuring only, never a
# runtime dependency of tripla). usage: tools/peer_race/setup_venv.sh [VENV_DIR]
set -eu
venv=${1:-build/peer_race/venv}
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet mitsuba numpy
"$venv/bin/python" -c 'import mitsuba; print("mitsuba", mitsuba.__version__)'
