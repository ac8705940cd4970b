# shellcheck shell=bash
# Shared set-up of ./auvform and scripts/test (sourced, not run):
#   auvform_install_packages [test]  installs the missing packages of scripts/packages.txt
#                             (and with "test" those of scripts/packages-test.txt) (apt-get)
#   auvform_build TARGET...   configures build/ (CMake, Release) once, then builds quietly;
#                             the log is build/build.log, its tail is shown on failure.

AUVFORM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
AUVFORM_BUILD_DIR="${AUVFORM_BUILD_DIR:-${AUVFORM_ROOT}/build}"  # override for a second tree

auvform_packages() {  # [test]
  local -a lists=("${AUVFORM_ROOT}/scripts/packages.txt")
  [[ "${1:-}" == test ]] && lists+=("${AUVFORM_ROOT}/scripts/packages-test.txt")
  grep -h -v -e '^[[:space:]]*#' -e '^[[:space:]]*$' "${lists[@]}"
}

auvform_install_packages() {  # [test]
  local -a all missing=() sudo=()
  mapfile -t all < <(auvform_packages "${1:-}")
  if dpkg -s "${all[@]}" >/dev/null 2>&1; then
    return 0
  fi
  local pkg
  for pkg in "${all[@]}"; do
    dpkg -s "${pkg}" >/dev/null 2>&1 || missing+=("${pkg}")
  done
  [[ ${#missing[@]} -eq 0 ]] && return 0
  if [[ "$(id -u)" -ne 0 ]]; then
    sudo=(sudo)
  fi
  echo "auvform: installing missing Debian packages: ${missing[*]}" >&2
  "${sudo[@]}" apt-get update >&2 || return 1
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y "${missing[@]}" >&2
}

# Shows the first error lines of a failed build (warnings can bury them) and its tail.
auvform_show_failure() {
  local what="$1" log="$2"
  echo "auvform: ${what}; full log: ${log}" >&2
  if grep -q -E 'error:|undefined reference|\*\*\*' "${log}"; then
    echo "--- first errors:" >&2
    grep -E 'error:|undefined reference|\*\*\*' "${log}" | head -n 15 >&2
  fi
  echo "--- last lines:" >&2
  tail -n 15 "${log}" >&2
}

auvform_build() {
  local log="${AUVFORM_BUILD_DIR}/build.log"
  mkdir -p "${AUVFORM_BUILD_DIR}"
  : >"${log}"
  if [[ ! -f "${AUVFORM_BUILD_DIR}/CMakeCache.txt" ]]; then
    echo "auvform: configuring ${AUVFORM_BUILD_DIR} (CMake, Release)" >&2
    if ! cmake -S "${AUVFORM_ROOT}" -B "${AUVFORM_BUILD_DIR}" -DCMAKE_BUILD_TYPE=Release \
        >>"${log}" 2>&1; then
      auvform_show_failure "CMake configuration failed" "${log}"
      return 1
    fi
  fi
  local -a targets=()
  local t
  for t in "$@"; do
    targets+=(--target "${t}")
  done
  local jobs
  jobs="$(nproc 2>/dev/null || echo 2)"
  if ! cmake --build "${AUVFORM_BUILD_DIR}" -j "${jobs}" "${targets[@]}" >>"${log}" 2>&1; then
    auvform_show_failure "build failed" "${log}"
    return 1
  fi
}
