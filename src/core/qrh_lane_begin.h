/* qrh_lane_begin.h - open the instruction-set region of one lane pass (re-includable; pair
 * with qrh_lane_end.h). QRH_LANE_ISA selects the target of every function defined until
 * qrh_lane_end.h: 2 AVX-512 (F, DQ), 1 AVX2, 0 the compiler's baseline (SSE2 on x86-64:
 * the 8-lane vectors are then split into 2-lane registers). The same source compiled for
 * each, selected at run time (src/core/block.c: __builtin_cpu_supports).
 * Floating-point contraction stays off in every region (GCC's default under -std=c11;
 * clang's needs the pragma), so no region forms a fused multiply-add: the three
 * instruction sets round every operation alike and give bit-identical results. */
#ifndef QRH_LANE_ISA
#error "define QRH_LANE_ISA (0 SSE2, 1 AVX2, 2 AVX-512) before including qrh_lane_begin.h"
#endif
#if defined(__x86_64__) || defined(__i386__)
#if QRH_LANE_ISA == 2
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512dq"))), apply_to = function)
#elif defined(__GNUC__)
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq")
#endif
#elif QRH_LANE_ISA == 1
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#elif defined(__GNUC__)
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
#endif
#endif
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif
