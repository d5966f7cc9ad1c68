#pragma once
// Function multiversioning for the vectorised loops: GCC compiles the function once per
// instruction set below and the loader picks the widest the CPU has (an ifunc). With
// -ffp-contract=off every clone rounds alike, so the choice changes no result.
// ThreadSanitizer crashes at start-up on ifunc resolvers (they run before its runtime is up),
// so its builds get the portable version only.
#if defined(__SANITIZE_THREAD__)
#define PGBENCH_SIMD_CLONES
#else
#define PGBENCH_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#endif
