/*
 * mcq_math.h - integer helpers of the fixed-point control path.
 *
 * Everything here is pure integer C99: no float type, no division operator
 * in the functions the 1 ms tick calls (a Cortex-M0 has neither an FPU nor
 * a divide instruction), no signed overflow and no shift of a negative
 * value. Rounding is "half away from zero" throughout (the rounding of
 * lroundf, which the float path uses), done on magnitudes so it is
 * symmetric in sign. Every narrowing saturates.
 */
#ifndef MCQ_MATH_H
#define MCQ_MATH_H

#include <stdbool.h>
#include <stdint.h>

/* 2*pi in Q40: round(2 pi 2^40), relative error 4e-14. 43 bits, so
 * 2 pi 1e6 (Q40) still fits 64 bits for the configuration-time muldivs. */
#define MCQ_TWO_PI_Q40 6908435304715ULL
/* 1.0 in Q30 (2^30), signed 64-bit. */
#define MCQ_ONE_Q30 1073741824LL

/* Saturate to int32. */
int32_t mcq_sat_s32(int64_t x);

/* round(x / 2^sh), half away from zero, 1 <= sh <= 62. Exact. */
int64_t mcq_rshift_round_s64(int64_t x, unsigned sh);

/* round(a * b / 2^sh), half away from zero, 1 <= sh <= 62.
 * Scaling: the full 95-bit product is formed from 32-bit halves of |a|,
 * so the result is exactly rounded. Overflow: saturates to
 * [-(2^63-1), 2^63-1] when the rounded result does not fit. Cost: two
 * 32x32->64 multiplies (the M0 runtime's __aeabi_lmul) and shifts. */
int64_t mcq_mul_s64_s32_rshift(int64_t a, int32_t b, unsigned sh);

/* round(a * b / 2^sh), half away from zero, 1 <= sh <= 62, for two
 * 64-bit operands (the robust controller's int64 gains times int64
 * states). Scaling: the full 126-bit product of the magnitudes is formed
 * from four 32x32 products, so the result is exactly rounded. Overflow:
 * saturates to +/-(2^63 - 1) when the rounded result does not fit. Cost:
 * four __aeabi_lmul and shifts, no divide. */
int64_t mcq_mul_s64_s64_rshift(int64_t a, int64_t b, unsigned sh);

/* Number of significant bits of x (0 for 0); 6 fixed steps, no loop. */
unsigned mcq_bit_length_u64(uint64_t x);

/* q = round(2^30 * num / den) for 0 <= num <= den, den > 0; q in
 * [0, 2^30]. den (and num with it) is first normalised below 2^31 by a
 * right shift found with a 6-step binary search, then 31 iterations of
 * restoring division run on 32-bit words: fixed cost (~31 shift, compare,
 * subtract steps, about 250 cycles on a Cortex-M0), no divide helper.
 * Error: < 0.5 LSB when den < 2^31; otherwise the truncation of the
 * normalisation adds at most 2 LSB (2^-29 relative). Returns 0 for
 * den == 0 (never in use: den = |s| + gamma with gamma > 0). */
uint32_t mcq_div_q30(uint64_t num, uint64_t den);

/* sin(2 pi phase / 2^32) in Q30. Quadrant from the top two bits, then
 * the odd Taylor series of sin(pi x / 2) on x in [0, 1] through x^13
 * (truncation < 6.7e-10) in Horner form with Q30 coefficients: total
 * error <= 4 LSB of Q30 (3.7e-9) over the full circle, checked
 * exhaustively on a fine grid by the unit tests. Fixed cost, no table. */
int32_t mcq_sin_q30(uint32_t phase_q32);
/* cos(2 pi phase / 2^32) = sin of the phase advanced a quarter turn. */
int32_t mcq_cos_q30(uint32_t phase_q32);

/* Configuration-time helper (not for the tick: ~128 iterations):
 * *out = round(a * b / c) with a 128-bit intermediate. Returns false,
 * leaving *out untouched, if c == 0 or the result exceeds max. */
bool mcq_muldiv_u64(uint64_t a, uint64_t b, uint64_t c, uint64_t max, uint64_t *out);

#endif /* MCQ_MATH_H */
