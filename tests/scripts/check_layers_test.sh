#!/usr/bin/env bash
# scripts/check-layers: passes on this tree; fails, naming the file and line, on a copy of
# the tree with one include planted upward (model/ including app/), and on one planted
# sideways (optim/ including model/: the optimisation adapter depends on common/ only).
set -euo pipefail
root="$1"
checker="${root}/scripts/check-layers"
fail() { echo "FAILED: $*" >&2; exit 1; }

"${checker}" "${root}" >/dev/null || fail "the checker rejects the real tree"

scratch="$(mktemp -d)"
trap 'rm -rf "${scratch}"' EXIT
for folder in common model controller lyapunov verification optim adversary scenario reports app; do
  cp -r "${root}/${folder}" "${scratch}/${folder}"
done
"${checker}" "${scratch}" >/dev/null || fail "the checker rejects an unchanged copy"

plant() {  # file line expected-message
  local file="$1" include="$2" expected="$3" out rc
  cp "${scratch}/${file}" "${scratch}/${file}.orig"
  printf '%s\n' "${include}" >>"${scratch}/${file}"
  set +e
  out="$("${checker}" "${scratch}" 2>&1)"
  rc=$?
  set -e
  mv "${scratch}/${file}.orig" "${scratch}/${file}"
  [[ ${rc} -eq 1 ]] || fail "planted '${include}' in ${file}: exit ${rc}, expected 1"
  grep -qF "${expected}" <<<"${out}" || fail "planted '${include}' in ${file}: output was: ${out}"
}
plant model/auv_dynamics.hpp '#include "app/commands.hpp"' "model/auv_dynamics.hpp:"
plant lyapunov/bounds.hpp '#include "verification/obligation.hpp"' "lyapunov/ includes verification/"
plant optim/ipopt_adapter.hpp '#include "model/auv_state.hpp"' "optim/ includes model/"
plant reports/figure.hpp '#include "tests/common/cli_support.hpp"' "reports/ includes tests/"
echo "check_layers_test: the tree passes, every planted include is caught"
