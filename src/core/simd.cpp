#include "core/simd.hpp"

namespace pgbench {

const char* simd_code_path() {
#if defined(__SANITIZE_THREAD__) || defined(PGBENCH_PORTABLE_ONLY)
  return "default (portable; this build has no clones)";
#elif defined(__aarch64__)
  return "aarch64 (Advanced SIMD, FMA)";
#elif !defined(__x86_64__)
  return "default (portable; no clones on this architecture)";
#elif defined(__clang__)
  // clang 14's __builtin_cpu_supports knows no "x86-64-vN", and its resolver's tests are its own
  return "chosen by clang's resolver (not reported in clang builds)";
#else
  // the tests of GCC's target_clones resolver for the clones of PGBENCH_SIMD_CLONES, in its order
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return "x86-64-v4 (AVX-512)";
  if (__builtin_cpu_supports("x86-64-v3")) return "x86-64-v3 (AVX2, FMA)";
  return "default (portable, scalar fma calls: slow)";
#endif
}

}  // namespace pgbench
