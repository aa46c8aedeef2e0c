#!/usr/bin/env bash
# Time to first result, as BENCHMARKS.md reports it: for each setting, a
# fresh clone of this repository with an empty target directory, the
# README's two commands one after the other, then the run time of the
# derive binary they built.
#
#   bench/time-to-first-result.sh 0 1 2 3 0/3
#
# A setting L compiles symbolica, numerica and graphica at opt-level L in
# the dev profile; S/N compiles symbolica at S and the other two at N.
# Prints one tab-separated row per setting. Takes minutes per setting: run
# nothing else meanwhile.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
export SYMBOLICA_HIDE_BANNER=1 CI=true
seconds() { date +%s.%N; }
since() { echo "$(seconds) - $1" | bc; }
median() { sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }

printf 'setting\tcargo run -p derive [s]\tcargo test --workspace [s]\tsymbolica rebuilt by tests\tregeneration [s]\tverify [s]\ttests\n'
for setting in "$@"; do
    s=${setting%/*}
    n=${setting#*/}
    work=$(mktemp -d)
    git clone -q "$repo" "$work/clone"
    cd "$work/clone"
    for package in symbolica numerica graphica; do
        level=$n
        [ "$package" = symbolica ] && level=$s
        printf '\n[profile.dev.package.%s]\nopt-level = %s\n' "$package" "$level" >> Cargo.toml
    done
    start=$(seconds)
    cargo run -q -p derive > "$work/run.log" 2>&1
    run=$(since "$start")
    start=$(seconds)
    cargo test --workspace > "$work/test.log" 2>&1
    test=$(since "$start")
    rebuilt=$(grep -c "Compiling symbolica" "$work/test.log" || true)
    counts=$(grep "^test result" "$work/test.log" | awk '{p += $4; f += $6} END {print p " passed, " f " failed"}')
    regenerate=$(for _ in 1 2 3 4 5; do
        start=$(seconds)
        target/debug/derive --out-dir "$work/out" > /dev/null
        since "$start"
    done | median)
    verify=$(for _ in 1 2 3; do
        start=$(seconds)
        target/debug/derive verify > /dev/null
        since "$start"
    done | median)
    printf '%s\t%.0f\t%.0f\t%s\t%.3f\t%.2f\t%s\n' "$setting" "$run" "$test" "$rebuilt" "$regenerate" "$verify" "$counts"
    cd "$repo"
    rm -rf "$work"
done
