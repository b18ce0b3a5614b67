#pragma once
// Hints to the compiler for the small fixed-size kernels, with portable fallbacks.

// Loops of a compile-time trip count unrolled completely, so that the kernels of a fixed size keep
// their operands in registers and lose their loop control.
#if defined(__clang__)
#define WBIK_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define WBIK_UNROLL _Pragma("GCC unroll 16")
#else
#define WBIK_UNROLL
#endif

// A helper that must be inlined for its caller's registers to stay registers.
#if defined(__GNUC__) || defined(__clang__)
#define WBIK_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define WBIK_ALWAYS_INLINE inline
#endif

// A cold helper (one that builds an error message and throws) kept out of its callers, so that
// their checks stay a compare and a branch.
#if defined(__GNUC__) || defined(__clang__)
#define WBIK_NOINLINE __attribute__((noinline, cold))
#else
#define WBIK_NOINLINE
#endif
