#!/usr/bin/env bash
# Rules of the tree that a reader or a re-run depends on:
#  * no tracked file mentions the internal specification file users do not have (the
#    project's own account is docs/theory.md);
#  * no tracked file cites a work-tracker issue ("issue N", "issues N, M", "(#N)") or the
#    internal style guide users do not have: a comment, heading or message says what the
#    thing is, or points to docs/theory.md or docs/style.md;
#  * every RapidCheck property runs through FixedProp (tests/common/rc_support.hpp), with a
#    fixed seed printed on failure, never through rc::prop's random seed;
#  * no Catch test name holds a ';': ctest (catch_discover_tests) splits names there, so
#    such a test ran under two names that match no test case, and "passed" without running.
# ROOT is checked; then, unless --rules-only is given, a copy of its files with each rule
# broken once (one planted line) must fail, naming the file.
set -euo pipefail
root="$1"
mode="${2:-}"
self="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"
cd "${root}"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files)
else
  mapfile -t files < <(find . -path ./build -prune -o -path './build-*' -prune -o -type f -print | sed 's#^\./##')
fi
status=0
# The names and patterns are assembled so that this script does not match itself.
spec_name="SPEC""\.md"
style_name="STYLE""\.md"
issue_pattern='\bissues? ?#?[0-9]''+|\(#[0-9]''+\)'
if hits="$(grep -n -I -E "${spec_name}" -- "${files[@]}" 2>/dev/null)"; then
  echo "FAILED: tracked files mention ${spec_name//\\/} (point to docs/theory.md instead):" >&2
  echo "${hits}" | head -n 20 >&2
  status=1
fi
if hits="$(grep -n -I -E "${style_name}" -- "${files[@]}" 2>/dev/null)"; then
  echo "FAILED: tracked files mention ${style_name//\\/} (point to docs/style.md instead):" >&2
  echo "${hits}" | head -n 20 >&2
  status=1
fi
if hits="$(grep -n -I -i -E "${issue_pattern}" -- "${files[@]}" 2>/dev/null)"; then
  echo "FAILED: tracked files cite an issue number (say what the thing is, or point to docs/theory.md):" >&2
  echo "${hits}" | head -n 20 >&2
  status=1
fi
mapfile -t tests < <(printf '%s\n' "${files[@]}" | grep -E '^tests/.*\.(cpp|hpp)$' | grep -v 'tests/common/rc_support.hpp')
if hits="$(grep -n -E '\brc::(prop|check)\(' -- "${tests[@]}" 2>/dev/null)"; then
  echo "FAILED: properties with a random seed (use auvform::test::FixedProp):" >&2
  echo "${hits}" >&2
  status=1
fi
if hits="$(grep -n -E 'TEST_CASE\("[^"]*;' -- "${tests[@]}" 2>/dev/null)"; then
  echo "FAILED: test names with ';' (ctest splits them there and runs nothing):" >&2
  echo "${hits}" >&2
  status=1
fi
[[ ${status} -eq 0 ]] || exit "${status}"
if [[ "${mode}" == --rules-only ]]; then
  exit 0
fi

# Each rule broken once, on a copy of the tree: the check must fail and name the file.
fail() { echo "FAILED: $*" >&2; exit 1; }
scratch="$(mktemp -d)"
trap 'rm -rf "${scratch}"' EXIT
tar -cf - -- "${files[@]}" | tar -xf - -C "${scratch}"
"${self}" "${scratch}" --rules-only >/dev/null 2>&1 || fail "the rules reject an unchanged copy of the tree"
plant() {  # file line expected-output
  local file="$1" line="$2" expected="$3" out rc
  cp "${scratch}/${file}" "${scratch}/${file}.orig"
  printf '%s\n' "${line}" >>"${scratch}/${file}"
  set +e
  out="$("${self}" "${scratch}" --rules-only 2>&1)"
  rc=$?
  set -e
  mv "${scratch}/${file}.orig" "${scratch}/${file}"
  [[ ${rc} -eq 1 ]] || fail "planted '${line}' in ${file}: exit ${rc}, expected 1"
  grep -qF "${expected}" <<<"${out}" || fail "planted '${line}' in ${file}: output was: ${out}"
}
plant README.md "## Reliability (Iss""ue 8)" "README.md:"
plant common/atomic_file.cpp "// the probe file (iss""ues 2, 8)" "common/atomic_file.cpp:"
plant scenarios/o3_proved.yaml "# sized as measured (#""6)" "scenarios/o3_proved.yaml:"
plant reports/html_page.cpp "// see iss""ue#7" "reports/html_page.cpp:"
plant common/scalar.hpp "/// (STY""LE.md, \"One model, three scalars\")" "common/scalar.hpp:"
plant docs/theory.md "See SP""EC.md." "docs/theory.md:"
plant tests/common/atomic_file_test.cpp "TEST_CASE(\"a; b\") {}" "tests/common/atomic_file_test.cpp:"
plant tests/common/atomic_file_test.cpp "const bool ok = rc::ch""eck(\"p\", [] {});" "tests/common/atomic_file_test.cpp:"
echo "tree_rules_test: no mention of the internal specification or style guide, no issue number, every property seeded, no ';' in a test name; each rule broken on a copy is caught"
