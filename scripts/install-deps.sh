#!/usr/bin/env bash
# Installs the Debian 12 packages pgbench needs, only those that are missing.
#   scripts/install-deps.sh --run    what building, running and installing pgbench needs (the main
#                                    job; help2man makes the man pages that cmake --install installs)
#   scripts/install-deps.sh          also the test dependencies (Catch2, clang-format, GNU parallel,
#                                    python3 with numpy, man-db, zsh and fish)
#   scripts/install-deps.sh --report also gnuplot-nox, for the figures of `pgbench report`
#   scripts/install-deps.sh --test   also clang and its fuzzer runtime, for the fuzz targets, and
#                                    valgrind, which runs the AVX2 code path (scripts/test.sh)
set -euo pipefail
pkgs=(build-essential cmake git libeigen3-dev libcli11-dev nlohmann-json3-dev libspdlog-dev zlib1g-dev help2man)
# parallel: tests/cluster/run.sh (the Slurm packages are installed by that script)
# python3: scripts/check-docs.py runs the docs' console examples
# python3-numpy: the external methods of examples/methods (their tests run /usr/bin/python3)
# man-db: renders the man pages (scripts/package-check.sh); zsh, fish: the completions' tests
[[ "${1:-}" != "--run" ]] && pkgs+=(clang-format catch2 parallel python3 python3-numpy man-db zsh fish)
[[ "${1:-}" == "--report" ]] && pkgs+=(gnuplot-nox)
[[ "${1:-}" == "--test" ]] && pkgs+=(clang libclang-rt-14-dev valgrind)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}" >&2
  SUDO=""
  [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present" >&2
fi
