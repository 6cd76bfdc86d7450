# Shared by the command-line tests that bound tripla's memory (sourced after check_lib.sh,
# with $tripla and $allowance_mib set): gpu_instancing_test.sh and
# tests/hostile/memory_test.sh.
#   bounded WANT_EXIT TEXT BUDGET_MIB ARGS...
# runs tripla with --max-memory BUDGET_MIB under /usr/bin/time -v and checks the exit code,
# that TEXT is in the output, that a refusal (exit 1) is one line on stderr, and that the peak
# RSS is within the budget plus $allowance_mib (the RSS no --max-memory estimate counts:
# tests/hostile/memory.cmake). `timeout` turns a hang into exit 124.
bounded() {
    local want=$1 text=$2 budget=$3
    shift 3
    checks=$((checks + 1))
    timeout "${TRIPLA_TEST_HANG_SECONDS:-60}" /usr/bin/time -v -o "$work/time" \
        "$tripla" "$@" --max-memory "${budget}M" >"$work/out" 2>"$work/err"
    local got=$?
    if [ "$got" -ne "$want" ] || ! grep -qF -- "$text" "$work/err" "$work/out"; then
        fail "$* --max-memory ${budget}M -> exit $got (want $want, text '$text'), output:"
        cat "$work/err" "$work/out"
        return
    fi
    if [ "$want" -eq 1 ] && [ "$(wc -l <"$work/err")" -ne 1 ]; then
        fail "$*: the refusal is not one line:"
        cat "$work/err"
    fi
    local rss_kib limit_kib
    rss_kib=$(sed -n 's/^\s*Maximum resident set size (kbytes): //p' "$work/time")
    limit_kib=$(((budget + allowance_mib) * 1024))
    if [ -z "$rss_kib" ] || [ "$rss_kib" -gt "$limit_kib" ]; then
        fail "$* --max-memory ${budget}M: peak RSS ${rss_kib:-?} KiB, over ${budget} MiB + the ${allowance_mib} MiB allowance"
    fi
}
