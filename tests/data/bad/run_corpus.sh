#!/usr/bin/env bash
# Runs every case of manifest.tsv through voltex_loadcheck under a memory cap and a timeout,
# and checks its exit code and that its output contains the expected fragment.
#   tests/data/bad/run_corpus.sh build/bin/voltex_loadcheck [MEMORY_KIB] [TIMEOUT_S]
# Defaults: 2 GiB of address space (ulimit -v) and 20 s per file; a hang is exit 124.
set -uo pipefail
loadcheck="$(realpath "$1")"
mem_kib="${2:-2097152}"
timeout_s="${3:-20}"
here="$(cd "$(dirname "$0")" && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
cd "$here"

failures=0 cases=0
while IFS=$'\t' read -r file mode code fragment; do
    [[ -z "$file" || "$file" == \#* ]] && continue
    cases=$((cases + 1))
    if [[ "$file" == fifo:* ]]; then  # git cannot store a FIFO; make one per case
        path="$scratch/${file#fifo:}"
        rm -f "$path" && mkfifo "$path"
    else
        path="$file"
    fi
    args=("$path")
    [[ "$mode" != scene ]] && args=("--$mode" "$path")
    output="$( (ulimit -v "$mem_kib"; timeout "$timeout_s" "$loadcheck" "${args[@]}") 2>&1)"
    rc=$?
    if [[ "$rc" != "$code" ]]; then
        echo "FAIL $file: exit $rc, expected $code: $output" | head -c 600; echo
        failures=$((failures + 1))
    elif [[ "$output" != *"$fragment"* ]]; then
        echo "FAIL $file: output lacks '$fragment': $output" | head -c 600; echo
        failures=$((failures + 1))
    elif [[ "$rc" != 0 && $(printf '%s\n' "$output" | grep -c '^error: ') != 1 ]]; then
        echo "FAIL $file: a refusal must be one 'error:' line: $output" | head -c 600; echo
        failures=$((failures + 1))
    fi
done <manifest.tsv
echo "hostile corpus: $cases cases, $failures failed"
[[ "$failures" == 0 ]]
