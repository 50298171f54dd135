#pragma once
/* SNAP_SIMD_CLONES: AVX2 clones of a hot element-wise loop, chosen at load
 * time by the CPU (GCC's target_clones, an ifunc), the baseline x86-64 code
 * elsewhere. The numbers are the same in both: AVX2 does not enable FMA, so
 * no multiply-add is contracted, and the loops keep their order of
 * operations (R0 = 1, v_p = 1e-3: F_p, W and the step sequence bit-identical,
 * 3-8 % less CPU per step in two noisy A/B series; docs/performance.md,
 * session 12). Off under the sanitizers and other compilers. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define SNAP_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SNAP_SIMD_CLONES
#endif
