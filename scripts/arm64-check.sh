#!/usr/bin/env bash
# The arm64 build and its numbers (scripts/test.sh runs it; docs/performance.md#arm64):
# cross-compiles pgbench with Debian's cross compiler and the arm64 packages of its libraries,
# then runs the regression check with the arm64 binary under qemu-user: the golden ci-sweep,
# made on x86-64, must come out bit for bit (std::fma rounds once on every architecture).
#   scripts/arm64-check.sh            install what is missing, build build/arm64, check
set -euo pipefail
cd "$(dirname "$0")/.."
SUDO=""
[[ $(id -u) -ne 0 ]] && SUDO=sudo
need=()
for p in crossbuild-essential-arm64 libspdlog-dev:arm64 libfmt-dev:arm64 zlib1g-dev:arm64 qemu-user-static; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if ((${#need[@]})); then
  echo "arm64-check: installing ${need[*]}" >&2
  dpkg --print-foreign-architectures | grep -qx arm64 || $SUDO dpkg --add-architecture arm64
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
cmake -S . -B build/arm64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake -DCMAKE_BUILD_TYPE=Release \
  -DPGBENCH_WERROR=ON -DBUILD_TESTING=OFF >/dev/null
cmake --build build/arm64 -j"$(nproc)" --target pgbench
file build/arm64/pgbench | grep -q "ARM aarch64" || { echo "arm64-check: build/arm64/pgbench is not an arm64 binary" >&2; exit 1; }
qemu=$(command -v qemu-aarch64-static || command -v qemu-aarch64)
# no `-L /usr/aarch64-linux-gnu`: that prefix holds the cross toolchain's glibc (2.36-8cross1),
# whose ld.so would load multiarch's libc.so.6 (libc6:arm64, 2.36-9+deb12u15, beside libspdlog and
# libfmt); the two versions' internal layouts differ and the first pthread_create loops forever
# in glibc's stack cache. Without a prefix, qemu takes /lib/ld-linux-aarch64.so.1 of libc6:arm64.
# the wrapper runs the sweep under qemu; the comparison runs natively where a native build is
native=build/ci/pgbench
[[ -x $native ]] || native="$qemu build/arm64/pgbench"
"$qemu" build/arm64/pgbench --version
PGBENCH_WRAPPER="$qemu" PGBENCH_COMPARE="$native" \
  bash scripts/regression-check.sh build/arm64/pgbench
