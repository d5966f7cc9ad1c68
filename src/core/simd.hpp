#pragma once
// Function multiversioning for the vectorised loops: GCC compiles the function once per
// instruction set below (x86-64-v4: AVX-512; x86-64-v3: AVX2 with FMA; the portable baseline)
// and the loader picks the widest the CPU has (an ifunc). With -ffp-contract=off and fused
// multiply-adds only where the source writes std::fma (a hardware instruction in the v3 and v4
// clones, glibc's correctly rounded fma() in the baseline one), every clone rounds alike, so
// the choice changes no result. The baseline clone of the plant kernel is not vectorised
// (each fma is a call), several times slower: a CPU without every x86-64-v3 feature (AVX2,
// BMI1/2, F16C, FMA, LZCNT, MOVBE), or a VM that hides one, gets it.
// ThreadSanitizer crashes at start-up on ifunc resolvers (they run before its runtime is up),
// so its builds get the portable version only, as do builds with -DPGBENCH_PORTABLE_ONLY=ON
// (what a CPU without FMA runs, to measure it on one that has it: docs/performance.md). Other architectures have no
// clones either: arm64's baseline has Advanced SIMD (NEON) and a fused multiply-add instruction, so its one version is
// vectorised and std::fma is an instruction there too.
#if defined(__SANITIZE_THREAD__) || !defined(__x86_64__) || defined(PGBENCH_PORTABLE_ONLY)
#define PGBENCH_SIMD_CLONES
#else
#define PGBENCH_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif

namespace pgbench {
// The clone the loader picks on this CPU, e.g. "x86-64-v4 (AVX-512)"; `pgbench --version` prints it.
const char* simd_code_path();
}  // namespace pgbench
