#!/bin/bash
# Install the Debian packages cubepack needs to build and test. Idempotent: a no-op when all are present.
set -euo pipefail

# One package a line; add new dependencies here.
packages=(
  build-essential
  cmake
  libeigen3-dev
  libcli11-dev
  nlohmann-json3-dev
  libgtest-dev
  libhdf5-dev
  python3-h5py
  libcpp-httplib-dev
  libsqlite3-dev
  libvtk9-dev
  libosmesa6-dev
  python3-vtk9
  chromium
  nodejs
  slurm-wlm
  munge
)

missing=()
for package in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$package" 2>/dev/null || true)
  if [[ "$status" != "installed" ]]; then
    missing+=("$package")
  fi
done

# The status page's front-end packages (uPlot; playwright-core for the browser test), exactly as the lock
# file pins them: installed when web/node_modules is missing or older than the lock file.
install_web_packages() {
  local web_dir
  web_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/web"
  if [[ ! -d "$web_dir/node_modules" || "$web_dir/package-lock.json" -nt "$web_dir/node_modules" ]]; then
    echo "setup: installing the status page's npm packages in $web_dir" >&2
    (cd "$web_dir" && npm ci --no-audit --no-fund)
    touch "$web_dir/node_modules"
  fi
}

if [[ ${#missing[@]} -eq 0 ]]; then
  install_web_packages
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
if [[ $(id -u) -eq 0 ]]; then
  as_root=()
elif command -v sudo >/dev/null; then
  as_root=(sudo)
else
  echo "setup: missing packages ${missing[*]}, and neither root nor sudo is available to install them" >&2
  exit 1
fi
"${as_root[@]}" apt-get update
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
install_web_packages
