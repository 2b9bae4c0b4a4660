#!/usr/bin/env bash
# Installs the Debian 12 packages HiTMap needs, only those that are missing. Idempotent; prints nothing
# when everything is present. Run as root or with sudo available.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libboost-graph-dev libboost-serialization-dev libboost-filesystem-dev
  libompl-dev ompl-demos          # OMPL 1.5.2 and ompl_benchmark_statistics
  libfcl-dev liboctomap-dev
  libpcl-dev                      # PCL 1.13 (common, io)
  libopencv-dev
  libsdformat-dev                 # libsdformat 12
  libceres-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-numpy sqlite3
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

sudo=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "install-deps: installing ${#missing[@]} missing packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" > /tmp/hitmap-install-deps.log 2>&1 || {
  echo "install-deps: apt-get install failed; see /tmp/hitmap-install-deps.log" >&2
  tail -20 /tmp/hitmap-install-deps.log >&2
  exit 1
}
echo "install-deps: done"
