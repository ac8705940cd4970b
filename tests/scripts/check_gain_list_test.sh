#!/usr/bin/env bash
# scripts/check-gain-list: passes on this tree; fails, naming the file, on a copy with a
# second gain list planted (a list of the keys as strings, as the campaign reader once had;
# a table of member pointers, as tune once had), and when it cannot read the one list.
set -euo pipefail
root="$1"
checker="${root}/scripts/check-gain-list"
fail() { echo "FAILED: $*" >&2; exit 1; }

"${checker}" "${root}" >/dev/null || fail "the checker rejects the real tree"

scratch="$(mktemp -d)"
trap 'rm -rf "${scratch}"' EXIT
mkdir -p "${scratch}/scripts"
cp "${root}/scripts/layers.txt" "${scratch}/scripts/"
mapfile -t folders < <(sed -nE 's/^([a-z_]+):.*/\1/p' "${root}/scripts/layers.txt")
for folder in "${folders[@]}" bench fuzz; do
  [[ -d "${root}/${folder}" ]] && cp -r "${root}/${folder}" "${scratch}/${folder}"
done
"${checker}" "${scratch}" >/dev/null || fail "the checker rejects an unchanged copy"

expect_failure() {  # what expected-message
  local what="$1" expected="$2" out rc
  set +e
  out="$("${checker}" "${scratch}" 2>&1)"
  rc=$?
  set -e
  [[ ${rc} -eq 1 ]] || fail "${what}: exit ${rc}, expected 1; output: ${out}"
  grep -qF "${expected}" <<<"${out}" || fail "${what}: output was: ${out}"
}

plant() {  # file text expected-message
  local file="$1" text="$2" expected="$3"
  cp "${scratch}/${file}" "${scratch}/${file}.orig"
  printf '%s\n' "${text}" >>"${scratch}/${file}"
  expect_failure "planted in ${file}" "${expected}"
  mv "${scratch}/${file}.orig" "${scratch}/${file}"
}
plant campaign/campaign_config.cpp \
  'const char* const kMyGains[] = {"kp", "kd", "lambda", "gamma_w", "kappa_w", "w_max", "gamma_v"};' \
  "campaign/campaign_config.cpp: names 7 of the 14 gains as string literals"
plant tuning/search.cpp \
  'double VehicleControlConfig::*const kF[] = {&VehicleControlConfig::gamma_w, &VehicleControlConfig::kappa_w,
  &VehicleControlConfig::w_max, &VehicleControlConfig::gamma_v, &VehicleControlConfig::kappa_v,
  &VehicleControlConfig::v_max, &VehicleControlConfig::gamma_rho};' \
  "tuning/search.cpp: names 7 of the 14 gains as member pointers"
# run/ is a layer too (read from scripts/layers.txt, not a list of folders of its own).
plant run/run_scenario.cpp \
  'const char* const kG[] = {"kp", "kd", "lambda", "gamma_w", "kappa_w", "w_max", "gamma_v"};' \
  "run/run_scenario.cpp: names 7 of the 14 gains as string literals"
# Without the layer list there is nothing to check: an error, not a pass.
mv "${scratch}/scripts/layers.txt" "${scratch}/scripts/layers.txt.orig"
expect_failure "no scripts/layers.txt" "read 0 layers from scripts/layers.txt"
mv "${scratch}/scripts/layers.txt.orig" "${scratch}/scripts/layers.txt"
# A gain added to the list is checked too: 15 gains, a file naming 8 of them fails.
mkdir -p "${scratch}/app"
cp "${scratch}/controller/gains.hpp" "${scratch}/controller/gains.hpp.orig"
sed -i 's|^\(\s*\){"epsilon", |\1{"new_gain", "-", GainSign::kPositive, nullptr, nullptr, 1, 2, 0},\n\1{"epsilon", |' \
  "${scratch}/controller/gains.hpp"
printf '%s\n' 'const char* k[] = {"new_gain", "kp", "kd", "lambda", "gamma_w", "kappa_w", "w_max", "gamma_v"};' \
  >"${scratch}/app/planted.cpp"
expect_failure "a list naming a gain added to kGains" "app/planted.cpp: names 8 of the 15 gains as string literals"
rm "${scratch}/app/planted.cpp"
# The list it cannot read is an error, not a pass.
printf '#pragma once\n' >"${scratch}/controller/gains.hpp"
expect_failure "an empty controller/gains.hpp" "read 0 gains from controller/gains.hpp"
mv "${scratch}/controller/gains.hpp.orig" "${scratch}/controller/gains.hpp"
"${checker}" "${scratch}" >/dev/null || fail "the checker rejects the restored copy"
echo "check_gain_list_test: the tree passes, every planted second gain list is caught"
