#pragma once
// GRAPPLE_SIMD_CLONES: compile a hot loop for AVX2 and for the x86-64 baseline (SSE2) and let
// the loader pick (GCC target_clones, an ifunc). SSE2 cannot vectorize loops that mix double
// compares with integer flags (no 64-bit integer compares), AVX2 can. "avx2" does not enable
// FMA, so both clones do the same IEEE operations in the same order: results are bit-identical
// on every x86-64 host (docs/detumble.md, "Reproducibility"). Off with -DGRAPPLE_NO_SIMD_CLONES
// and on other compilers or architectures.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(GRAPPLE_NO_SIMD_CLONES)
#define GRAPPLE_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define GRAPPLE_SIMD_CLONES
#endif
