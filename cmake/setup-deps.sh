#!/usr/bin/env bash
# Idempotent set-up: installs the Debian packages sphaml needs when any is missing,
# and does nothing when all are present. Needs root (or sudo) only when installing.
set -euo pipefail

packages=(cmake ninja-build g++ pkg-config
          libeigen3-dev catch2 libbenchmark-dev libhdf5-dev libcli11-dev
          # VTK XML particle files (.vtu, .vtp) in sphaml::io
          libpugixml-dev
          # hypre (the peers benchmark and the sphaml::mpi component) and Open MPI with mpiexec
          libhypre-dev libopenmpi-dev openmpi-bin
          # one HDF5 file from all ranks (sphaml::mpi_io), beside the serial libhdf5-dev
          libhdf5-openmpi-dev
          python3-matplotlib python3-h5py python3-numpy
          # sanitizers and fuzzing (presets asan, tsan, fuzz): GCC brings ASan/UBSan itself;
          # clang with its runtimes (libFuzzer, TSan) and LLVM's libomp, whose Archer tool
          # tells TSan about OpenMP synchronisation; llvm-14 for llvm-symbolizer
          clang-14 libclang-rt-14-dev libomp-14-dev llvm-14
          # the API reference (preset and target docs)
          doxygen)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "sphaml set-up: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
