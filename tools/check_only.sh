#!/bin/sh
# The launcher of the tools' compile check (tools/CMakeLists.txt, TRIPLA_TOOLS_CHECK): runs a
# compile command, which -fsyntax-only keeps from writing an object, or skips a link; then
# leaves the empty file the rule names after -o, so that ninja sees the step done and does not
# run it again until a source changes.
mode=$1
shift
if [ "$mode" = compile ]; then
    "$@" || exit
fi
out=
while [ $# -gt 0 ]; do
    if [ "$1" = -o ]; then out=$2; fi
    shift
done
if [ -n "$out" ]; then : > "$out"; fi
