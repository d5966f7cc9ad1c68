#pragma once
// Included before every file of an arm64 build (CMakeLists.txt): Eigen's matrix-product kernel
// for doubles on arm64 (GeneralBlockPanelKernel.h) accumulates with these two NEON intrinsics,
// which fuse a*b+c, while on x86-64 its SSE2 kernel multiplies and adds apart. Defined as a
// multiply and an add (two roundings; the build has -ffp-contract=off), every product rounds as
// on x86-64, and eNAC's least squares give the same bits (docs/performance.md#arm64). The
// project's own fused multiply-adds are std::fma, which these do not touch.
#if defined(__aarch64__)
#include <arm_neon.h>
#define vfmaq_n_f64(c, a, b) vaddq_f64((c), vmulq_n_f64((a), (b)))
#define vfmaq_laneq_f64(c, a, b, lane) vaddq_f64((c), vmulq_laneq_f64((a), (b), (lane)))
#endif
