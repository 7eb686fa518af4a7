#pragma once
// The instruction set a translation unit is compiled for, as the build sets it: the SIMD kernels
// (the query kernels, the block kinematics) are compiled once per instruction set with
// SPHEREGUARD_SIMD_ISA = 0 (scalar: plain loops, baseline x86-64), 1 (AVX2 + FMA) or 2 (AVX-512
// F/VL/BW/DQ, 8 lanes with mask registers); every other file sees 0. Each instruction set's code
// lives in its own inline namespace (SPHEREGUARD_ISA_NS), so that no two of them share a symbol and
// the linker can never pick one instruction set's copy of an inline function for another's caller;
// the kernels' entry points (simd/kernels.hpp) live in SPHEREGUARD_KERNELS_NS.

#ifndef SPHEREGUARD_SIMD_ISA
#define SPHEREGUARD_SIMD_ISA 0
#endif

#if SPHEREGUARD_SIMD_ISA == 2
#if !defined(__AVX512F__) || !defined(__AVX512VL__) || !defined(__FMA__)
#error "SPHEREGUARD_SIMD_ISA=2 needs -mavx512f -mavx512vl -mavx512bw -mavx512dq -mfma"
#endif
#define SPHEREGUARD_ISA_NS isa_avx512
#define SPHEREGUARD_KERNELS_NS kernels_avx512
#elif SPHEREGUARD_SIMD_ISA == 1
#if !defined(__AVX2__) || !defined(__FMA__)
#error "SPHEREGUARD_SIMD_ISA=1 needs -mavx2 -mfma"
#endif
#define SPHEREGUARD_ISA_NS isa_avx2
#define SPHEREGUARD_KERNELS_NS kernels_avx2
#elif SPHEREGUARD_SIMD_ISA == 0
#define SPHEREGUARD_ISA_NS isa_scalar
#define SPHEREGUARD_KERNELS_NS kernels_scalar
#else
#error "SPHEREGUARD_SIMD_ISA: expected 0 (scalar), 1 (avx2) or 2 (avx512)"
#endif
