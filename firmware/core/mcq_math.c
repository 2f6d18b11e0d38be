/* SPDX-License-Identifier: MIT */
/* mcq_math.c - integer helpers of the fixed-point control path; contract in mcq_math.h. */
#include "mcq_math.h"

unsigned mcq_bit_length_u64(uint64_t x)
{
    const uint32_t hi = (uint32_t)(x >> 32);
    return (hi != 0u) ? (64u - mcq_clz_u32(hi)) : (32u - mcq_clz_u32((uint32_t)x));
}

uint32_t mcq_div_q30(uint64_t num, uint64_t den)
{
    if (den == 0u) {
        return 0u;
    }
    if (num >= den) {
        return (uint32_t)1u << 30;
    }
    /* Reciprocal seeds: entry i = floor(2^24 / (257 + i)), i = 0..255, is
     * 2^15 times the reciprocal of the upper end of the normalised divisor
     * interval [(256 + i) 2^23, (257 + i) 2^23), so the seed is below
     * 2^47 / d for every d of its interval, by less than 2^-8. An entry
     * off either way shows as a wrong quotient in test_mcq_math's
     * per-interval cases (too high: a quotient above the true one; too low:
     * a deficit beyond the two corrections). */
    static const uint16_t recip_seed_q15[256] = {
        65280u, 65027u, 64776u, 64527u, 64280u, 64035u, 63791u, 63550u,
        63310u, 63072u, 62836u, 62601u, 62368u, 62137u, 61908u, 61680u,
        61455u, 61230u, 61008u, 60787u, 60567u, 60349u, 60133u, 59918u,
        59705u, 59493u, 59283u, 59074u, 58867u, 58661u, 58457u, 58254u,
        58052u, 57852u, 57653u, 57456u, 57260u, 57065u, 56871u, 56679u,
        56488u, 56299u, 56111u, 55924u, 55738u, 55553u, 55370u, 55188u,
        55007u, 54827u, 54648u, 54471u, 54295u, 54120u, 53946u, 53773u,
        53601u, 53430u, 53261u, 53092u, 52924u, 52758u, 52593u, 52428u,
        52265u, 52103u, 51941u, 51781u, 51622u, 51463u, 51306u, 51150u,
        50994u, 50840u, 50686u, 50533u, 50382u, 50231u, 50081u, 49932u,
        49784u, 49636u, 49490u, 49344u, 49200u, 49056u, 48913u, 48770u,
        48629u, 48489u, 48349u, 48210u, 48072u, 47934u, 47798u, 47662u,
        47527u, 47393u, 47259u, 47127u, 46995u, 46863u, 46733u, 46603u,
        46474u, 46345u, 46218u, 46091u, 45964u, 45839u, 45714u, 45590u,
        45466u, 45343u, 45221u, 45100u, 44979u, 44858u, 44739u, 44620u,
        44501u, 44384u, 44267u, 44150u, 44034u, 43919u, 43804u, 43690u,
        43577u, 43464u, 43351u, 43240u, 43129u, 43018u, 42908u, 42799u,
        42690u, 42581u, 42473u, 42366u, 42259u, 42153u, 42048u, 41943u,
        41838u, 41734u, 41630u, 41527u, 41425u, 41323u, 41221u, 41120u,
        41020u, 40920u, 40820u, 40721u, 40622u, 40524u, 40427u, 40329u,
        40233u, 40136u, 40041u, 39945u, 39850u, 39756u, 39662u, 39568u,
        39475u, 39383u, 39290u, 39199u, 39107u, 39016u, 38926u, 38836u,
        38746u, 38657u, 38568u, 38479u, 38391u, 38304u, 38216u, 38130u,
        38043u, 37957u, 37871u, 37786u, 37701u, 37617u, 37532u, 37449u,
        37365u, 37282u, 37200u, 37117u, 37035u, 36954u, 36873u, 36792u,
        36711u, 36631u, 36551u, 36472u, 36393u, 36314u, 36235u, 36157u,
        36080u, 36002u, 35925u, 35848u, 35772u, 35696u, 35620u, 35544u,
        35469u, 35394u, 35320u, 35246u, 35172u, 35098u, 35025u, 34952u,
        34879u, 34807u, 34735u, 34663u, 34592u, 34521u, 34450u, 34379u,
        34309u, 34239u, 34169u, 34100u, 34030u, 33961u, 33893u, 33825u,
        33756u, 33689u, 33621u, 33554u, 33487u, 33420u, 33354u, 33288u,
        33222u, 33156u, 33091u, 33026u, 32961u, 32896u, 32832u, 32768u
    };
    /* d in [2^31, 2^32), n <= d: exact below 2^32, truncated above. */
    uint32_t d;
    uint32_t n;
    const uint32_t den_hi = (uint32_t)(den >> 32);
    if (den_hi != 0u) {
        const unsigned k = 32u - mcq_clz_u32(den_hi); /* 1..32 */
        d = (uint32_t)(den >> k);
        n = (uint32_t)(num >> k);
    } else {
        const unsigned z = mcq_clz_u32((uint32_t)den); /* num < den: no bit lost */
        d = (uint32_t)den << z;
        n = (uint32_t)num << z;
    }
    /* x0 ~ 2^47 / d (Q15 of 2^32/d), below it by less than 2^-8. */
    const uint32_t x0 = recip_seed_q15[(d >> 23) - 256u];
    /* Newton from below, Q31: e = 2^47 - d x0 in [0, 2^39], x1 = x0 2^16 +
     * x0 e / 2^31 (e / 2^8 fits 32 bits). Relative deficit of x1 below
     * 2^63/d: < 2^-16 + 2^-31. x1 < 2^32 since it stays below 2^63/d. */
    const uint64_t e1 = ((uint64_t)1u << 47) - mcq_mul_u32_u16(d, x0); /* x0 < 2^16 */
    const uint32_t x1 =
        (x0 << 16) + (uint32_t)(mcq_mul_u32_u16((uint32_t)(e1 >> 8), x0) >> 23);
    /* Second step: e = 2^63 - d x1 in [0, 2^47.1]; deficit of x2 < 1.5 2^-31. */
    const uint64_t e2 = ((uint64_t)1u << 63) - mcq_mul_u32_u32(d, x1);
    const uint32_t x2 = x1 + (uint32_t)(mcq_mul_u32_u32(x1, (uint32_t)(e2 >> 16)) >> 47);
    /* q ~ floor(2^31 n / d) = floor(n (2^63/d) / 2^32): at most
     * n 2^31/d * 1.5 2^-31 + 1 < 2.5 below, never above; the remainder
     * r = 2^31 n - q d is then in [0, 3 d) and two conditional steps make
     * it exact. */
    uint32_t q = (uint32_t)(mcq_mul_u32_u32(n, x2) >> 32);
    uint64_t r = ((uint64_t)n << 31) - mcq_mul_u32_u32(q, d);
    if (r >= d) {
        r -= d;
        q++;
    }
    if (r >= d) {
        q++;
    }
    /* q = floor(2^31 num / den) <= 2^31; halve with rounding. */
    return (q + 1u) >> 1;
}

/* sin(pi x / 2) for x = f / 2^30 in [0, 1], Q30 in and out. f, x^2 and
 * every Horner partial sum are in [0, 1.58] in Q30, so they fit int32 and
 * each step is one exactly rounded 32x32 product. */
static int64_t sin_quarter_q30(int32_t f)
{
    /* c_k = round(2^30 (pi/2)^(2k+1) / (2k+1)!), k = 0..6. */
    static const int32_t sin_coef_q30[7] = {1686629713, 693598668, 85569306, 5026995,
                                            172272,     3864,      61};
    const int32_t x2 = (int32_t)mcq_mul_s32_s32_rshift(f, f, 30);
    int32_t y = sin_coef_q30[6];
    for (int k = 5; k >= 0; --k) {
        y = sin_coef_q30[k] - (int32_t)mcq_mul_s32_s32_rshift(y, x2, 30);
    }
    return mcq_mul_s32_s32_rshift(y, f, 30);
}

int32_t mcq_sin_q30(uint32_t phase_q32)
{
    const uint32_t quadrant = phase_q32 >> 30;
    const uint32_t f_u = phase_q32 & 0x3FFFFFFFu;
    int32_t f = (int32_t)f_u;
    if ((quadrant == 1u) || (quadrant == 3u)) {
        f = (int32_t)MCQ_ONE_Q30 - f; /* sin(pi/2 + y) = sin(pi/2 - y) */
    }
    int64_t s = sin_quarter_q30(f);
    /* The rounded coefficients overshoot 1 by one LSB at a quarter turn. */
    s = (s > MCQ_ONE_Q30) ? MCQ_ONE_Q30 : ((s < 0) ? 0 : s);
    return (int32_t)((quadrant >= 2u) ? -s : s);
}

int32_t mcq_cos_q30(uint32_t phase_q32)
{
    return mcq_sin_q30(phase_q32 + ((uint32_t)1u << 30)); /* wraps modulo 2^32 */
}

bool mcq_muldiv_u64(uint64_t a, uint64_t b, uint64_t c, uint64_t max, uint64_t *out)
{
    if (c == 0u) {
        return false;
    }
    const uint64_t a0 = a & 0xFFFFFFFFULL;
    const uint64_t a1 = a >> 32;
    const uint64_t b0 = b & 0xFFFFFFFFULL;
    const uint64_t b1 = b >> 32;
    const uint64_t p00 = a0 * b0;
    const uint64_t p01 = a0 * b1;
    const uint64_t p10 = a1 * b0;
    const uint64_t p11 = a1 * b1;
    /* 128-bit sum hi:lo of p11 2^64 + (p01 + p10) 2^32 + p00. */
    const uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFULL) + (p10 & 0xFFFFFFFFULL);
    uint64_t lo = (p00 & 0xFFFFFFFFULL) | (mid << 32);
    uint64_t hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    /* + c/2 for round-half-up. */
    const uint64_t half = c >> 1;
    lo += half;
    if (lo < half) {
        hi++;
    }
    if (hi >= c) {
        return false; /* quotient >= 2^64 */
    }
    uint64_t r = hi;
    uint64_t q = 0u;
    for (int i = 63; i >= 0; --i) {
        const bool carry = (r >> 63) != 0u;
        r = (r << 1) | (lo >> 63);
        lo <<= 1;
        q <<= 1;
        if (carry || (r >= c)) {
            r -= c;
            q |= 1u;
        }
    }
    if (q > max) {
        return false;
    }
    *out = q;
    return true;
}
