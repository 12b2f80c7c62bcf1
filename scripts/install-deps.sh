#!/usr/bin/env bash
# Installs the Debian packages VolVis needs to build, test and run. As root it runs apt-get;
# otherwise it prints the exact command to run and fails if anything is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libcli11-dev nlohmann-json3-dev zlib1g-dev libpng-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libgdcm-dev libnifti2-dev libtiff-dev libblosc-dev libhdf5-dev libxml2-dev
  # gdcmconv, which compresses the DICOM series of the tests and bench/dicom_decoding.sh.
  libgdcm-tools
  libopenmpi-dev openmpi-bin
  libimgui-dev libglfw3-dev libgl-dev xvfb xauth libgl1-mesa-dri
  clang-14 libclang-rt-14-dev
  # The Python module, for Debian's python3: pybind11 and NumPy to build and run it; pytest
  # and the interoperability tests' readers and writers (zarr); Pillow and imageio for the
  # examples; pip and venv for `pip install .`. VTK, mrcfile and h5py write the files of
  # the other formats' interoperability tests.
  pybind11-dev python3-dev python3-numpy python3-pytest
  python3-nibabel python3-pydicom python3-tifffile python3-zarr python3-pil python3-imageio
  python3-vtk9 python3-mrcfile python3-h5py
  python3-setuptools python3-wheel python3-pip python3-venv
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  echo "Missing packages. Run:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
