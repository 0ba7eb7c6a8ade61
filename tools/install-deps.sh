#!/usr/bin/env bash
# Checks for the Debian packages dustsph needs and installs the missing ones
# with apt-get when run as root; otherwise prints the command to run.
set -euo pipefail
packages=(g++ make pkg-config git libeigen3-dev libhdf5-dev libgsl-dev
          libtomlplusplus-dev libcli11-dev libgtest-dev hdf5-tools
          bats bats-assert bats-support bats-file time
          python3 python3-numpy python3-h5py python3-matplotlib python3-scipy python3-pytest)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -eq 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
else
  echo "install-deps: missing Debian packages; run:" >&2
  echo "  sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
