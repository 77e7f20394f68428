#!/usr/bin/env bash
# Install the Debian 12 packages the project needs when run as root, or print the exact
# apt-get line and fail. Usage: tools/ensure-deps.sh [extra-package ...]
set -euo pipefail
packages=(cmake ninja-build g++ libeigen3-dev catch2 libcli11-dev nlohmann-json3-dev
          libtomlplusplus-dev libsqlite3-dev sqlite3 zlib1g-dev libdeflate-dev pkg-config python3 python3-numpy python3-matplotlib python3-can clang-format clang-tidy
          # cross targets (ECU images under qemu, aarch64 Linux tests)
          gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
          g++-aarch64-linux-gnu qemu-user
          # real SocketCAN inside a VM (tools/vcan-vm.py) and fuzzing (libFuzzer)
          qemu-system-x86 busybox-static can-utils cpio clang libclang-rt-14-dev
          # a one-node Slurm for the campaign's job-array test (tools/slurm-local.sh)
          slurmctld slurmd slurm-client munge "$@")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -eq 0 ]; then
  echo "ensure-deps: installing ${missing[*]}" >&2
  if [ -z "${SFTC_APT_UPDATED:-}" ]; then apt-get update -q >&2; fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q "${missing[@]}" >&2
else
  echo "ensure-deps: missing packages; run as root:" >&2
  echo "  apt-get install -y ${missing[*]}" >&2
  exit 1
fi
