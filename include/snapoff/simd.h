#pragma once
/* SNAP_SIMD_CLONES: AVX2 clones of a hot element-wise loop, chosen at load
 * time by the CPU (GCC's target_clones, an ifunc), the baseline x86-64 code
 * elsewhere. The numbers are the same in both: AVX2 does not enable FMA, so
 * no multiply-add is contracted, and the loops keep their order of
 * operations (R0 = 1, v_p = 1e-3: F_p, W and the step sequence bit-identical,
 * 3-8 % less CPU per step in two noisy A/B series; docs/performance.md,
 * session 12). Off under the sanitizers and other compilers; SNAP_SIMD_X86
 * says where it is on (also the guard of AVX2 intrinsics in a function of
 * target("avx2"), dispatched with __builtin_cpu_supports). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define SNAP_SIMD_X86 1
#define SNAP_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SNAP_SIMD_CLONES
#endif

/* Four doubles as one value (GCC's vector extensions: one AVX2 register in
 * the clones, two SSE2 ones in the baseline code), the lane masks of their
 * compares (-1 or 0 per lane), and loads and stores at any alignment. The
 * kernels that use them (src/reduce.c, src/czm/wang.c,
 * src/integrator/error_norm.c, src/contact/dense.c) hold explicit lanes, so
 * their sums keep a fixed order. */
typedef double    SnapV4 __attribute__((vector_size(4 * sizeof(double))));
typedef long long SnapV4i __attribute__((vector_size(4 * sizeof(long long))));
#define SNAP_V4_LOAD(v, p) __builtin_memcpy(&(v), (p), sizeof(SnapV4))
#define SNAP_V4_STORE(p, v) __builtin_memcpy((p), &(v), sizeof(SnapV4))
