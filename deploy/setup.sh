#!/usr/bin/env bash
# Installs every Debian package swarmsweep needs (idempotent) and builds it into build/.
# Usage: deploy/setup.sh [--no-build] [--tests]
#   --tests  also the packages only the tests need (headless Chromium, its driver, Selenium)
set -euo pipefail
for arg in "$@"; do
  case "${arg}" in
    -h | --help) sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    --no-build | --tests) ;;
    *) echo "setup: unknown option '${arg}' (see --help)" >&2; exit 2 ;;
  esac
done
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
log="${root}/build/setup.log"
mkdir -p "${root}/build"
: > "${log}"

packages=(
  build-essential cmake ninja-build pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libspdlog-dev libgtest-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libssl-dev
  libcpp-httplib-dev zlib1g-dev
  clang libclang-rt-14-dev
  python3 python3-matplotlib python3-numpy python3-yaml procps iproute2
)

for arg in "$@"; do
  [ "${arg}" = "--tests" ] && packages+=(chromium chromium-driver python3-selenium)
done

fail() {
  echo "setup: $1 (log: ${log})" >&2
  tail -n 20 "${log}" >&2 || true
  exit 1
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${#missing[@]} Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq >>"${log}" 2>&1 || fail "apt-get update failed"
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >>"${log}" 2>&1 || fail "apt-get install failed"
fi

# The fake autopilot of the MAVLink tests (node-mavlink, pinned by its package-lock.json).
if ! command -v npm >/dev/null 2>&1; then
  echo "setup: installing Debian's nodejs and npm"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get install -y -qq --no-install-recommends nodejs npm >>"${log}" 2>&1 || fail "apt-get install nodejs npm failed"
fi
fake="${root}/tests/fake_autopilot"
if [ ! -f "${fake}/node_modules/.package-lock.json" ] || [ "${fake}/package-lock.json" -nt "${fake}/node_modules/.package-lock.json" ]; then
  echo "setup: installing the fake autopilot's npm packages (tests/fake_autopilot)"
  npm ci --prefix "${fake}" --no-audit --no-fund >>"${log}" 2>&1 || fail "npm ci in tests/fake_autopilot failed"
fi

for arg in "$@"; do [ "${arg}" = "--no-build" ] && exit 0; done

echo "setup: building into build/ (log: build/setup.log)"
cmake -S "${root}" -B "${root}/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >>"${log}" 2>&1 || fail "cmake configure failed"
cmake --build "${root}/build" -j "$(nproc)" >>"${log}" 2>&1 || fail "build failed"
echo "setup: done"
