#!/usr/bin/env bash
# scripts/readme-figures: the README's cheap figures (simulate, lyapunov, verify and
# check-certificate of the shipped scenarios) agree with a fresh run of this build's auvform;
# a stale figure planted in a copy of the README fails the check with its id, the quoted and
# the fresh value, and --fill writes the fresh value back; a quoted output line planted wrong
# is named with its run; an unknown tag is refused. Also:
# every docs/theory.md#anchor the README links to names a heading of docs/theory.md.
#   tests/scripts/readme_figures_test.sh ROOT AUVFORM_BINARY
set -euo pipefail
root="$1"
binary="$2"
script="${root}/scripts/readme-figures"
fail() { echo "FAILED: $*" >&2; exit 1; }
# check_copy CODE WHAT: runs the check on the copy with the kept runs; sets ${out}; the exit
# code must be CODE.
check_copy() {
  local code="$1" what="$2" rc
  set +e
  out="$("${script}" --check --only cheap --readme "${copy}" --runs "${scratch}/runs" --reuse 2>&1)"
  rc=$?
  set -e
  [[ ${rc} -eq ${code} ]] || fail "${what}: exit ${rc}, expected ${code}; output: ${out}"
}

scratch="$(mktemp -d)"
trap 'rm -rf "${scratch}"' EXIT

# (i) The real README against a fresh run (the runs are kept for the cases below).
"${script}" --check --only cheap --readme "${root}/README.md" --auvform "${binary}" \
  --runs "${scratch}/runs" >"${scratch}/real.txt" 2>&1 \
  || fail "the README's cheap figures disagree with a fresh run:
$(grep -v '^ok ' "${scratch}/real.txt")"
grep -q ' 0 stale$' "${scratch}/real.txt" || fail "no summary line: $(tail -3 "${scratch}/real.txt")"

# (ii) A stale figure planted in a copy: the first tagged late error, 0.20 m, made 0.31.
copy="${scratch}/README.md"
tag='<!-- fig simulate.late_error -->'
grep -qF "${tag}0.20<!-- /fig -->" "${root}/README.md" || fail "the README has no ${tag}0.20 to plant into"
sed "0,/${tag}0.20/s//${tag}0.31/" "${root}/README.md" >"${copy}"
check_copy 1 "planted stale figure"
expected='STALE  simulate.late_error: README says 0.31, a fresh run gives 0.20'
grep -qF "${expected}" <<<"${out}" || fail "planted stale figure: no line '${expected}' in: ${out}"
[[ "$(grep -c '^STALE' <<<"${out}")" -eq 1 ]] || fail "planted stale figure: other figures reported stale: ${out}"
grep -q ' 1 stale$' <<<"${out}" || fail "planted stale figure: summary does not count it: ${out}"

# --fill writes the fresh value back: the copy is the README again, byte for byte.
"${script}" --fill --only cheap --readme "${copy}" --runs "${scratch}/runs" --reuse >/dev/null 2>&1 \
  || fail "--fill on the planted copy failed"
cmp -s "${copy}" "${root}/README.md" || fail "--fill did not restore the README: $(diff "${root}/README.md" "${copy}" | head)"

# A quoted output line planted wrong: the check names the run and the line it lacks.
quote='<!-- out check_certificate -->`certificate accepted`'
grep -qF "${quote}" "${root}/README.md" || fail "the README has no ${quote} to plant into"
sed "0,/<!-- out check_certificate -->\`certificate accepted\`/s//<!-- out check_certificate -->\`certificate approved\`/" \
  "${root}/README.md" >"${copy}"
check_copy 1 "planted stale quote"
grep -qF "STALE  out check_certificate (README line" <<<"${out}" || fail "planted stale quote: not named: ${out}"
grep -qF "certificate approved" <<<"${out}" || fail "planted stale quote: the missing line is not shown: ${out}"
[[ "$(grep -c '^STALE' <<<"${out}")" -eq 1 ]] || fail "planted stale quote: other lines reported stale: ${out}"

# An unknown figure id is a malformed README (exit 2), named.
sed "0,/${tag}/s//<!-- fig simulate.no_such_figure -->/" "${root}/README.md" >"${copy}"
check_copy 2 "unknown figure id"
grep -qF "unknown figure ids ['simulate.no_such_figure']" <<<"${out}" || fail "unknown figure id: ${out}"

# Every link into docs/theory.md names a heading there (GitHub's anchors).
python3 - "${root}" <<'PY' || fail "the README links to docs/theory.md anchors that do not exist"
import re, sys
root = sys.argv[1]
def slug(heading):
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")
anchors, fenced = set(), False
for line in open(f"{root}/docs/theory.md", encoding="utf-8"):
    fenced ^= line.startswith("```")
    if not fenced and re.match(r"#{1,6} ", line):
        anchors.add(slug(line.lstrip("#")))
readme = open(f"{root}/README.md", encoding="utf-8").read()
missing = sorted({a for a in re.findall(r"docs/theory\.md#([\w\-]+)", readme)} - anchors)
for a in missing:
    print(f"README.md links to docs/theory.md#{a}, which is no heading of docs/theory.md", file=sys.stderr)
sys.exit(1 if missing else 0)
PY
echo "readme figures: $(tail -1 "${scratch}/real.txt")"
