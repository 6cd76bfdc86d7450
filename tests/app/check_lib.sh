# Shared by the command-line test scripts (sourced): a scratch folder removed on exit, and
# counted checks with a plain "N passed, N failed" summary.
#   expect_run <exit code> <text the output must contain> <program> <args...>
#   check <description> <command...>     passes when the command succeeds
#   finish                                prints the summary, exits non-zero on a failure
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
checks=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

expect_run() {
    local want=$1 text=$2
    shift 2
    checks=$((checks + 1))
    "$@" >"$work/out" 2>"$work/err"
    local got=$?
    if [ "$got" -ne "$want" ] || ! grep -qF -- "$text" "$work/err" "$work/out"; then
        fail "$* -> exit $got (want $want, text '$text'), output:"
        cat "$work/err" "$work/out"
    fi
}

check() {
    local what=$1
    shift
    checks=$((checks + 1))
    "$@" || fail "$what"
}

finish() {
    echo "$((checks - failures)) passed, $failures failed"
    [ "$failures" -eq 0 ]
}
