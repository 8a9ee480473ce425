#!/bin/sh
# Installs what fieldtrack needs to build and test, from Debian 12's packages; only what is
# missing, so it is cheap to run again. Run as root (or with sudo available).
set -eu

packages="build-essential cmake pkg-config git ca-certificates
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev coinor-libipopt-dev liblapack-dev libblas-dev
  libcairo2-dev fonts-dejavu-core libbullet-dev
  libosmesa6-dev libegl-dev libegl-mesa0
  libopencv-core-dev libopencv-imgproc-dev libopencv-videoio-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  slurm-wlm munge
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  clang libclang-rt-14-dev time"

missing=""
for p in $packages; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done

if [ -n "$missing" ]; then
  if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
  echo "fieldtrack setup: installing$missing"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends $missing
else
  echo "fieldtrack setup: all packages present"
fi
