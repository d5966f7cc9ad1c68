# Cross-compiling for arm64 with Debian's cross compiler (crossbuild-essential-arm64) and the
# arm64 -dev packages of multiarch (dpkg --add-architecture arm64): scripts/arm64-check.sh.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# the libraries of /usr/lib/aarch64-linux-gnu (and their CMake packages), headers of /usr/include
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
# the binaries run under qemu-user (ctest, and the build's own steps that run pgbench)
find_program(PGBENCH_QEMU NAMES qemu-aarch64-static qemu-aarch64)
if(PGBENCH_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${PGBENCH_QEMU})
endif()
