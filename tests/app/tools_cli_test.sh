#!/usr/bin/env bash
# The tools' bad command lines (tools/cli/parse_command_line.h): an unknown option and a value
# that does not convert or fails its check each exit 2 with one line on stderr, which starts
# with the tool's name and names the option; --help exits 0. The arguments are the tools this
# build has (the ci preset builds them all; the sanitized build only tripla_image_diff).
# Usage: tools_cli_test.sh TOOL...
set -u
. "$(dirname "$0")/check_lib.sh"

# refused OPTION TOOL ARGS...: exit 2 and one line on stderr, "TOOL: ...OPTION...".
refused() {
    local option=$1 name
    shift
    name=$(basename "$1")
    expect_run 2 "$option" "$@"
    check "$*: stderr is not one line starting '$name: ': $(cat "$work/err")" \
        test "$(wc -l <"$work/err")" -eq 1 -a "$(grep -c "^$name: " "$work/err")" -eq 1
}

for tool in "$@"; do
    # With what each tool requires given, so that the error is the one under test.
    case $(basename "$tool") in
    tripla_bench_rays) required=(--scene "$work/none.glb") ;;
    tripla_study) required=() ;;
    tripla_image_diff) required=(a.exr b.exr) ;;
    tripla_gen_env) required=(-o "$work/sky.exr") ;;
    *)
        check "no command lines listed for $tool" false
        continue
        ;;
    esac
    refused --no-such-option "$tool" "${required[@]}" --no-such-option
    case $(basename "$tool") in
    tripla_bench_rays)
        refused --stream "$tool" "${required[@]}" --stream abc
        refused --runs "$tool" "${required[@]}" --runs 3
        refused --stream-kernels "$tool" "${required[@]}" --stream-kernels warp9
        ;;
    tripla_image_diff) refused --max-rel-mse "$tool" "${required[@]}" --max-rel-mse abc ;;
    tripla_gen_env) refused --sun-radius "$tool" "${required[@]}" --sun-radius 90 ;;
    tripla_study) refused --runs "$tool" --runs abc ;;
    esac
    expect_run 0 "--help" "$tool" --help
done
finish
