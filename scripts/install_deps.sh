#!/usr/bin/env bash
# Installs every Debian 12 package the project needs to build, test and plot.
# Run as root (or with sudo). Idempotent: packages already present are skipped by apt.
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config ninja-build
  libzmq3-dev cppzmq-dev
  libprotobuf-dev protobuf-compiler
  libeigen3-dev
  libhdf5-dev hdf5-tools
  libyaml-cpp-dev
  libssl-dev
  nlohmann-json3-dev
  libcairo2-dev fonts-dejavu-core zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev libomp-dev
  # the cluster tests (label cluster): a real single-node Slurm, network namespaces, /usr/bin/time
  slurmctld slurmd munge slurm-client iproute2 time
  # dem_liggghts, the LIGGGHTS-backed DEM service (issue 12)
  liggghts libliggghts-dev libopenmpi-dev
  # the AVX2 build's start-up check, run on emulated CPUs (tests/CMakeLists.txt, CpuCheck.*)
  qemu-user
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  echo "install_deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install_deps: all packages present"
fi
