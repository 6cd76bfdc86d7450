#!/bin/sh
# Makes the race's Python venv with Mitsuba 3 from PyPI (a peer for measuring only, never a
# runtime dependency of tripla). usage: tools/peer_race/setup_venv.sh [VENV_DIR]
# Mitsuba's llvm_ad_rgb variant JIT-compiles through a libLLVM it loads at run time: Debian's
# LLVM 14 is too old for it and 15 aborts, so the venv also gets PyPI's karellen-llvm-core
# (libLLVM.so.N and the libc++ it links against). race_table.py finds both in the venv; other
# runs set the two variables printed at the end.
set -eu
venv=${1:-build/peer_race/venv}
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet mitsuba numpy karellen-llvm-core
"$venv/bin/python" -c 'import mitsuba; print("mitsuba", mitsuba.__version__)'
venv=$(cd "$venv" && pwd)
libllvm=$(ls "$venv"/lib/libLLVM.so.* 2>/dev/null | head -n 1)
libcxx=$(ls "$venv"/lib/*/libc++.so.1.0 2>/dev/null | head -n 1)
if [ -z "$libllvm" ] || [ -z "$libcxx" ]; then
    echo "setup_venv.sh: karellen-llvm-core left no libLLVM.so.* or libc++.so.1.0 in $venv/lib" >&2
    exit 1
fi
# libLLVM asks for libc++.so.1, libc++abi.so.1 and libunwind.so.1; some versions of the wheel
# ship only the .so.1.0 files.
for f in "$(dirname "$libcxx")"/*.so.1.0; do
    [ -e "${f%.0}" ] || ln -s "$(basename "$f")" "${f%.0}"
done
echo "llvm_ad_rgb: DRJIT_LIBLLVM_PATH=$libllvm LD_LIBRARY_PATH=$(dirname "$libcxx")"
DRJIT_LIBLLVM_PATH=$libllvm LD_LIBRARY_PATH=$(dirname "$libcxx") "$venv/bin/python" -c \
    'import mitsuba as mi; mi.set_variant("llvm_ad_rgb"); print("llvm_ad_rgb loads")'
