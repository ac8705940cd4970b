#!/usr/bin/env bash
# Rules of the tree that a reader or a re-run depends on:
#  * no tracked file mentions the internal specification file users do not have (the
#    project's own account is docs/theory.md);
#  * every RapidCheck property runs through FixedProp (tests/common/rc_support.hpp), with a
#    fixed seed printed on failure, never through rc::prop's random seed;
#  * no Catch test name holds a ';': ctest (catch_discover_tests) splits names there, so
#    such a test ran under two names that match no test case, and "passed" without running.
set -euo pipefail
root="$1"
cd "${root}"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files)
else
  mapfile -t files < <(find . -path ./build -prune -o -path './build-*' -prune -o -type f -print | sed 's#^\./##')
fi
status=0
# The name is assembled so that this script does not match itself.
spec_name="SPEC""\.md"
if hits="$(grep -n -I -E "${spec_name}" -- "${files[@]}" 2>/dev/null)"; then
  echo "FAILED: tracked files mention ${spec_name//\\/} (point to docs/theory.md instead):" >&2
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
[[ ${status} -eq 0 ]] && echo "tree_rules_test: no mention of the internal specification, every property seeded, no ';' in a test name"
exit "${status}"
