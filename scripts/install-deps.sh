#!/bin/sh
# Installs the Debian 12 packages remesh6d builds and tests with (idempotent; as root).
set -e
PACKAGES="cmake g++ make libgmsh-dev gmsh libeigen3-dev doctest-dev"
if ! dpkg -s $PACKAGES >/dev/null 2>&1; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $PACKAGES >/dev/null
fi
