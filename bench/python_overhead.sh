#!/usr/bin/env bash
# The Python module's overhead over the CLI for one simulation of the built-in default:
# REPS back-to-back runs (alternating) of `build/app/auvform simulate --out DIR` and of
# `python3 -c 'import auvform; auvform.simulate(out_dir=DIR)'` (interpreter start, import
# and the run, as a user pays it), each timed whole; prints the medians and the ratio.
#   bench/python_overhead.sh [REPS]     (default 7; build/ must hold auvform and _auvform)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${AUVFORM_BUILD_DIR:-${root}/build}"
reps="${1:-7}"
interpreter="$(cat "${build}/python/interpreter.txt")"
out="$(mktemp -d)"
trap 'rm -rf "${out}"' EXIT
export PYTHONPATH="${build}/python"
now() { date +%s.%N; }
cli=() py=()
for ((i = 0; i < reps; i++)); do
  t0=$(now); "${build}/app/auvform" simulate --out "${out}/cli" >/dev/null 2>&1; t1=$(now)
  "${interpreter}" -c "import auvform; auvform.simulate(out_dir='${out}/py')"; t2=$(now)
  cli+=("$(echo "${t1} - ${t0}" | bc -l)") py+=("$(echo "${t2} - ${t1}" | bc -l)")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }
c=$(median "${cli[@]}") p=$(median "${py[@]}")
printf 'simulate, built-in default, %d runs each: CLI median %.3f s, Python median %.3f s, overhead %+.1f %%\n' \
  "${reps}" "${c}" "${p}" "$(echo "(${p} / ${c} - 1) * 100" | bc -l)"
