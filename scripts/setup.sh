# shellcheck shell=bash
# Shared set-up of ./auvform and scripts/test (sourced, not run):
#   auvform_install_packages [test]  installs the missing packages of scripts/packages.txt
#                             (and with "test" those of scripts/packages-test.txt) (apt-get)
#   auvform_build TARGET...   configures build/ (CMake, Release, the options of the array
#                             AUVFORM_CMAKE_OPTIONS) once, then builds quietly with a
#                             progress line on a terminal; the log is build/build.log, its
#                             first errors and tail are shown on failure.

AUVFORM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
AUVFORM_BUILD_DIR="${AUVFORM_BUILD_DIR:-${AUVFORM_ROOT}/build}"  # override for a second tree
# The main job alone: no test or benchmark programs (and none of their packages).
AUVFORM_CMAKE_OPTIONS=(-DCMAKE_BUILD_TYPE=Release)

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

# CMake options every tree gets: Ninja when installed (its [n/m] lines give the progress
# line below) and ccache as the compiler launcher when installed (a rebuild of unchanged
# sources is a cache hit; CCACHE_DIR moves the cache, CCACHE_DISABLE=1 turns it off).
auvform_cmake_generator_options() {
  local -a opts=()
  command -v ninja >/dev/null 2>&1 && opts+=(-G Ninja)
  command -v ccache >/dev/null 2>&1 && opts+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  printf '%s\n' "${opts[@]}"
}

# Configures AUVFORM_BUILD_DIR (CMake) when it has no cache yet; later arguments are extra
# CMake options (e.g. -DAUVFORM_BUILD_TESTS=ON). An existing tree keeps its generator, and
# is re-configured only when one of the options differs from its cache or its build files
# are missing (a configure that failed).
auvform_configure() {
  local log="${AUVFORM_BUILD_DIR}/build.log" what="${AUVFORM_CONFIGURE_WHAT:-Release}"
  local -a gen=() extra=("$@")
  mkdir -p "${AUVFORM_BUILD_DIR}"
  local cache="${AUVFORM_BUILD_DIR}/CMakeCache.txt"
  if [[ -f "${cache}" ]]; then
    local opt key value stale=0
    for opt in "${extra[@]}"; do
      [[ "${opt}" == -D*=* ]] || continue
      key="${opt#-D}"; value="${key#*=}"; key="${key%%=*}"; key="${key%%:*}"
      grep -q -E "^${key}(:[A-Z]+)?=${value}\$" "${cache}" || stale=1
    done
    # A configure that failed part-way leaves a cache but no build files: configure again.
    [[ -f "${AUVFORM_BUILD_DIR}/build.ninja" || -f "${AUVFORM_BUILD_DIR}/Makefile" ]] || stale=1
    [[ ${stale} -eq 0 ]] && return 0
  else
    mapfile -t gen < <(auvform_cmake_generator_options)
  fi
  echo "auvform: configuring ${AUVFORM_BUILD_DIR} (CMake, ${what})" >&2
  if ! cmake -S "${AUVFORM_ROOT}" -B "${AUVFORM_BUILD_DIR}" "${gen[@]}" "${extra[@]}" \
      >>"${log}" 2>&1; then
    auvform_show_failure "CMake configuration failed" "${log}"
    return 1
  fi
}

# Reads the build tool's output and, on a terminal, keeps one line up to date:
# "building auvform: 47/88 reports/figure.cpp" (Ninja) or "building auvform: 66%" (make).
auvform_build_progress() {  # log
  local log="$1" line done_total pct file
  if [[ ! -t 2 ]]; then
    cat >>"${log}"
    return 0
  fi
  while IFS= read -r line; do
    printf '%s\n' "${line}" >>"${log}"
    if [[ "${line}" =~ ^\[([0-9]+/[0-9]+)\]\ (Building|Linking)\ [A-Z]+\ [a-z\ ]*([^ ]+)$ ]]; then
      done_total="${BASH_REMATCH[1]}"
      file="${BASH_REMATCH[3]##*/}"
      file="${file%.o}"
      printf '\r\033[Kbuilding auvform: %s %s' "${done_total}" "${file}" >&2
    elif [[ "${line}" =~ ^\[\ *([0-9]+)%\] ]]; then
      pct="${BASH_REMATCH[1]}"
      printf '\r\033[Kbuilding auvform: %s%%' "${pct}" >&2
    fi
  done
  printf '\r\033[K' >&2
}

# Builds TARGET... (all without targets) in AUVFORM_BUILD_DIR, configuring it first if
# needed with the options in AUVFORM_CMAKE_OPTIONS (an array). Quiet: the log is
# build/build.log; a failure shows its first errors and its tail.
auvform_build() {
  local log="${AUVFORM_BUILD_DIR}/build.log"
  mkdir -p "${AUVFORM_BUILD_DIR}"
  : >"${log}"
  auvform_configure "${AUVFORM_CMAKE_OPTIONS[@]}" || return 1
  local -a targets=()
  local t
  for t in "$@"; do
    targets+=(--target "${t}")
  done
  local jobs
  jobs="$(nproc 2>/dev/null || echo 2)"
  set -o pipefail
  if ! cmake --build "${AUVFORM_BUILD_DIR}" -j "${jobs}" "${targets[@]}" 2>&1 |
      auvform_build_progress "${log}"; then
    auvform_show_failure "build failed" "${log}"
    return 1
  fi
}
