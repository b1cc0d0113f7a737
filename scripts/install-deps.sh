#!/usr/bin/env bash
# Installs the Debian 12 packages hedcut needs to build, test and run.
# Safe to run again: apt-get skips what is already there.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake ninja-build pkg-config ca-certificates \
  libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libglvnd-dev \
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-video-dev \
  libopencv-contrib-dev \
  libcli11-dev nlohmann-json3-dev libglm-dev \
  glslang-tools \
  libgtest-dev libgmock-dev libbenchmark-dev \
  libavformat-dev libavcodec-dev libswscale-dev libswresample-dev libavutil-dev \
  libglfw3-dev xvfb xauth \
  librsvg2-bin libcairo2-dev poppler-utils \
  clang libclang-rt-14-dev \
  parallel slurm-wlm munge \
  python3 python3-dev python3-numpy pybind11-dev \
  man-db groff-base
