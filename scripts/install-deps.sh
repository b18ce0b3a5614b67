#!/usr/bin/env bash
# Installs wbik's build and test dependencies from Debian's packages (Debian 12 "bookworm"):
# compiler, CMake, Eigen, urdfdom, GoogleTest, Google Benchmark, CLI11 and nlohmann-json (for
# wbik-info and the examples' command lines), as references in tests and benchmarks KDL and FCL,
# for the Python module and its tests pybind11, the Python headers, numpy, pytest,
# dask.distributed and matplotlib (for /usr/bin/python3), clang with its sanitizer and
# libFuzzer runtimes for the fuzz preset (scripts/fuzz.sh), and for the viewer (viewer/) node,
# npm and Chromium, then the viewer's npm packages (three.js, urdf-loader, puppeteer-core) from
# its lock file. Non-interactive and idempotent: packages already present are left as they
# are. Runs as root (a fresh machine has no sudo) or through sudo.
#
#   bash scripts/install-deps.sh               # everything needed to build and test
#   bash scripts/install-deps.sh --with-plots  # the same (matplotlib is now always installed)
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  liborocos-kdl-dev libkdl-parser-dev libfcl-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-distributed python3-matplotlib
  chromium
  clang libclang-rt-14-dev
)
# Debian's node and npm, unless a node with npm is installed already (e.g. from NodeSource, whose
# nodejs package conflicts with Debian's npm).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi
for arg in "$@"; do
  case "$arg" in
    --with-plots) packages+=(python3-matplotlib python3-numpy) ;;
    -h | --help)
      sed -n '2,13s/^# \{0,1\}//p' "$0"
      exit 0
      ;;
    *)
      echo "install-deps: unknown argument '$arg' (try --help)" >&2
      exit 2
      ;;
  esac
done

installed() {
  local status
  status=$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]]
}

missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done
# The viewer's npm packages, exactly as locked; skipped when node_modules is already from this
# lock file.
install_viewer_packages() {
  local viewer
  viewer="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/viewer"
  if ! command -v npm >/dev/null 2>&1; then
    echo "install-deps: npm not found, the viewer's packages are not installed" >&2
    return 0
  fi
  if [[ -f "$viewer/node_modules/.package-lock.json" &&
        "$viewer/node_modules/.package-lock.json" -nt "$viewer/package-lock.json" ]]; then
    echo "install-deps: viewer/node_modules is up to date"
    return 0
  fi
  echo "install-deps: npm ci in viewer/"
  (cd "$viewer" && npm ci --no-audit --no-fund --loglevel=error)
}

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  install_viewer_packages
  exit 0
fi

SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "install-deps: missing ${missing[*]}; run this script as root (sudo is not installed)" >&2
    exit 1
  fi
  SUDO=(sudo)
fi
# Passed through env because sudo drops the caller's environment.
apt=("${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get)
echo "install-deps: installing ${missing[*]}"
"${apt[@]}" update -qq
# Keep existing configuration files and never ask: the script must run without a terminal.
"${apt[@]}" install -y -qq --no-install-recommends -o Dpkg::Use-Pty=0 \
  -o Dpkg::Options::=--force-confdef -o Dpkg::Options::=--force-confold "${missing[@]}"

for p in "${missing[@]}"; do
  installed "$p" || { echo "install-deps: $p did not install" >&2; exit 1; }
done
echo "install-deps: installed ${missing[*]}"
install_viewer_packages
