#!/usr/bin/env bash
# Installs the Debian 12 packages that tableclear's build, tests and benchmarks need, and the
# tools the test command uses (clang-format-14 for the format check, chromium for the browser test).
# Idempotent: when every package is already installed it does nothing (no network access).
# Must run as root (or with sudo available) the first time.
set -euo pipefail

PACKAGES=(
  build-essential cmake ccache pkg-config
  libeigen3-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libfcl-dev libccd-dev liboctomap-dev libqhull-dev
  liburdfdom-dev liburdfdom-headers-dev
  libompl-dev
  libpcl-dev libopencv-dev
  libmujoco-dev libosmesa6-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format-14 python3
  clang-14 libclang-rt-14-dev util-linux  # libFuzzer (scripts/fuzz.sh); prlimit (hostile-input tests)
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest  # the Python bindings (python/)
  slurm-wlm munge  # the single-node Slurm test of the sharded bench (tests/slurm/)
  chromium  # headless browser for the report's browser test (tests/report/test_render_cli.cpp)
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "setup: missing packages (${missing[*]}) and not root; run as root" >&2; exit 1
  fi
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
