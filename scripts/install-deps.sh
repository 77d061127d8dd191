#!/usr/bin/env bash
# Installs the Debian packages mpsim builds with, only those that are missing, so that a fresh
# machine needs nothing but this repository. Idempotent: a second run changes nothing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libsystemc-dev             # the SystemC kernel (2.3.4, built as C++17: see CMakeLists.txt)
  libboost-dev libboost-program-options-dev
  libboost-wave-dev libboost-thread-dev libboost-filesystem-dev   # mplc's C preprocessor (Boost.Wave)
  libgtest-dev googletest    # GoogleTest under CTest
  libopenimageio-dev         # images out (renders, heat maps)
  libtomlplusplus-dev        # machine models in models/*.toml
  nlohmann-json3-dev         # stats JSON in and out (re-costing reads it back)
  zlib1g-dev                 # the timing trace in the stats, deflated
  libvolpack1-dev            # the MRI head brainsmall.den and VolPack, the paper's reference [17]
)
if [ "${MPSIM_WITH_CLANG:-0}" = 1 ]; then packages+=(clang libclang-rt-14-dev); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
