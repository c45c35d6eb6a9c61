#!/usr/bin/env bash
# Installs ihi's build dependencies from Debian packages. Idempotent: quiet and fast when all is present.
# `--browser` adds Chromium and Python for the report-in-a-browser test (label validation).
set -euo pipefail
PKGS=(build-essential cmake g++ pkg-config
      libcgal-dev libgmp-dev libmpfr-dev libeigen3-dev libboost-dev
      libgtest-dev libgmock-dev libbenchmark-dev
      libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
      unzip libxml2-utils
      pybind11-dev python3-dev python3-numpy python3-pandas python3-distributed python3-matplotlib python3-pytest
      python3-pip python3-setuptools python3-wheel python3-venv python3-tqdm)
if [ "${1:-}" = "--browser" ]; then PKGS=(chromium python3 fonts-dejavu-core); fi
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "ihi setup: installing ${missing[*]}" >&2
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
