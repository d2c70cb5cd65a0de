#!/usr/bin/env bash
# Installs everything kitchenmap needs to build, test and run, from Debian 12 packages.
# Idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  build-essential cmake ccache pkg-config
  libpcl-dev libeigen3-dev libflann-dev liblz4-dev zlib1g-dev
  libcgal-dev libsvm-dev liboctomap-dev libceres-dev
  libgtest-dev libgmock-dev
  libcli11-dev nlohmann-json3-dev libtbb-dev
  liburdfdom-tools octomap-tools
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present" >&2
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}" >&2
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
