#!/usr/bin/env bash
# scripts/check-layers: passes on this tree; fails, naming the file and line, on a copy of
# the tree with one include planted upward (model/ including app/), on one planted
# sideways (optim/ including model/: the optimisation adapter depends on common/ only) and
# on one between siblings (campaign/ including tuning/); fails on a layer file that builds
# on a folder no earlier line defines, and on a README table in another order.
set -euo pipefail
root="$1"
checker="${root}/scripts/check-layers"
fail() { echo "FAILED: $*" >&2; exit 1; }

"${checker}" "${root}" >/dev/null || fail "the checker rejects the real tree"

scratch="$(mktemp -d)"
trap 'rm -rf "${scratch}"' EXIT
for folder in $(sed -n -E 's/^([a-z_]+):.*/\1/p' "${root}/scripts/layers.txt"); do
  cp -r "${root}/${folder}" "${scratch}/${folder}"
done
mkdir -p "${scratch}/scripts"
cp "${root}/scripts/layers.txt" "${scratch}/scripts/layers.txt"
cp "${root}/README.md" "${scratch}/README.md"
"${checker}" "${scratch}" >/dev/null || fail "the checker rejects an unchanged copy"

rejects() {  # file sed-expression expected-message: the edited copy must fail with it
  local file="$1" edit="$2" expected="$3" out rc
  cp "${scratch}/${file}" "${scratch}/${file}.orig"
  sed -i -E "${edit}" "${scratch}/${file}"
  cmp -s "${scratch}/${file}" "${scratch}/${file}.orig" && fail "the edit '${edit}' changed nothing in ${file}"
  set +e
  out="$("${checker}" "${scratch}" 2>&1)"
  rc=$?
  set -e
  mv "${scratch}/${file}.orig" "${scratch}/${file}"
  [[ ${rc} -eq 1 ]] || fail "edit '${edit}' of ${file}: exit ${rc}, expected 1"
  grep -qF "${expected}" <<<"${out}" || fail "edit '${edit}' of ${file}: output was: ${out}"
}
plant() {  # file include-line expected-message: the line appended must be caught
  rejects "$1" "\$a $2" "$3"
}
plant model/auv_dynamics.hpp '#include "app/commands.hpp"' "model/auv_dynamics.hpp:"
plant lyapunov/bounds.hpp '#include "verification/obligation.hpp"' "lyapunov/ includes verification/"
plant optim/ipopt_adapter.hpp '#include "model/auv_state.hpp"' "optim/ includes model/"
plant reports/figure.hpp '#include "tests/common/cli_support.hpp"' "reports/ includes tests/"
plant campaign/sample.hpp '#include "tuning/tune.hpp"' "campaign/ includes tuning/"
rejects scripts/layers.txt 's/^adversary: lyapunov optim$/adversary: lyapunov optim runner/' \
  "adversary builds on 'runner', which no earlier line defines"
rejects scripts/layers.txt 's/^campaign: run$/campaign: run tuning/;s/^tuning: run$/tuning: run campaign/' \
  "tuning builds on 'campaign', which no earlier line defines"
rejects README.md 's/^\| 9a \| `tuning\/`/| 9a | `campaign\/`/;s/^\| 9b \| `campaign\/`/| 9b | `tuning\/`/' \
  "README.md: the layer table lists"
"${checker}" "${scratch}" >/dev/null || fail "the checker rejects the restored copy"
echo "check_layers_test: the tree passes, every planted include, layer-file error and README table order is caught"
