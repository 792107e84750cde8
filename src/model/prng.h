/* prng.h — shakelab's own random numbers: xoshiro256** seeded by splitmix64.
 *
 * Fixed integer arithmetic, so a seed gives the same stream on every machine
 * and compiler (rand() does not). Each motion of a set draws from its own
 * stream, derived from (seed, index), so motion i does not depend on how
 * many motions are generated or on which thread generates it. */
#ifndef SL_PRNG_H
#define SL_PRNG_H

#include <math.h>
#include <stdint.h>

struct sl_prng {
    uint64_t s[4];
};

static inline uint64_t sl_splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15u);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
    return z ^ (z >> 31);
}

static inline void sl_prng_seed(struct sl_prng *r, uint64_t seed, uint64_t stream)
{
    uint64_t x = seed ^ (stream * 0xD1B54A32D192ED03u);
    for (int i = 0; i < 4; i++)
        r->s[i] = sl_splitmix64(&x);
}

static inline uint64_t sl_prng_next(struct sl_prng *r)
{
    uint64_t *s = r->s;
    uint64_t x = s[1] * 5;
    uint64_t out = ((x << 7) | (x >> 57)) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = (s[3] << 45) | (s[3] >> 19);
    return out;
}

/* uniform in [0, 1) with 53 random bits */
static inline double sl_prng_uniform(struct sl_prng *r)
{
    return (double)(sl_prng_next(r) >> 11) * 0x1.0p-53;
}

/* standard normal, by Box and Muller's transform of two uniforms (the
 * cosine branch; the first uniform taken from (0, 1]) */
static inline double sl_prng_normal(struct sl_prng *r)
{
    double u = 1.0 - sl_prng_uniform(r), w = sl_prng_uniform(r);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * w);
}

#endif
