#!/usr/bin/env bash
# Installs wbik's build and test dependencies from Debian's packages.
# Non-interactive and idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liborocos-kdl-dev libkdl-parser-dev
)
# Plotting the pouring figures is optional; pass --with-plots to get matplotlib too.
if [[ "${1:-}" == "--with-plots" ]]; then
  packages+=(python3-matplotlib python3-numpy)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
