/* numpy's random Generator(PCG64) in C: the same numbers, bit for bit, as the Python models draw (issue 21).
 *
 *   QcsRandom g, streams[2];
 *   qcs_random_seed(&g, seed);                  == g = numpy.random.default_rng(seed)
 *   qcs_random_spawn(&g, 2, streams);           == streams = numpy.random.default_rng(seed).spawn(2)
 *   qcs_random_standard_normal(&g);             == g.standard_normal()
 *   qcs_random_normal(&g, loc, scale);          == g.normal(loc, scale)
 *   qcs_random_next_double(&g);                 == g.random()
 *
 * The stream is numpy's (numpy 1.17 and later; numpy keeps it across versions and platforms):
 * - SeedSequence(seed, spawn_key): the seed and the spawn key are cut into 32-bit words (lowest first; 0 is one
 *   word), the seed padded with zeros to the pool size 4 when there is a spawn key, and hashed into a pool of 4
 *   words (numpy's hashmix/mix with its constants); generate_state(4, uint64) hashes the pool out again.
 * - PCG64: a 128-bit LCG (multiplier 0x2360ED051FC65DA44385DF649FCCF645) with output XSL-RR, seeded from those 4
 *   words as numpy's pcg64_set_seed: state = words[0]:words[1], increment = words[2]:words[3] (high:low).
 * - next_double = (next_uint64 >> 11) * 2^-53.
 * - standard_normal: numpy's 256-strip ziggurat (tables in qcs_ziggurat_tables.h, made by gen_ziggurat.py):
 *   one 64-bit draw gives the strip (8 bits), the sign (1) and the magnitude (52); outside a strip's core, the
 *   wedge is tested against exp(-x^2/2), the tail drawn by Marsaglia's method with log1p(-u).
 * - normal(loc, scale) = loc + scale * standard_normal, as numpy computes it.
 * exp and log1p are the C library's, as numpy's: on one libm the draws are the bits numpy gives with it.
 *
 * Spawning: numpy's Generator.spawn(n) gives the children spawn_key + (i,) for the next n values of i of that
 * SeedSequence, whatever was drawn before. qcs_random_spawn takes the parent as const, so it always gives the
 * first n children (i = 0 .. n-1): those of default_rng(seed).spawn(n), and of spawn(n) on a spawned child for
 * grandchildren. Spawn keys up to QCS_RANDOM_MAX_SPAWN_DEPTH deep are held; qcs_random_spawn refuses (returns
 * -1, children untouched) to go deeper.
 *
 * The 128-bit arithmetic uses unsigned __int128 where the compiler has it, else two 64-bit halves with the same
 * bits (define QCS_RANDOM_NO_INT128 to force those; tests/test_native_random.py runs both). The state is plain
 * integers in QcsRandom, the same layout either way, so an FMU state copies or serializes it as it is.
 *
 * Header-only: every function is static inline (no warning for the ones a unit does not call).
 */
#ifndef QCS_NUMPY_RANDOM_H
#define QCS_NUMPY_RANDOM_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "qcs_ziggurat_tables.h"

#if defined(__SIZEOF_INT128__) && !defined(QCS_RANDOM_NO_INT128)
#define QCS_RANDOM_INT128 1
__extension__ typedef unsigned __int128 qcs_random_u128; /* __extension__: no -pedantic warning */
#else
#define QCS_RANDOM_INT128 0
#endif

#define QCS_RANDOM_MAX_SPAWN_DEPTH 8

typedef struct {
    uint64_t state_high, state_low;         /* the PCG64 state, 128 bits */
    uint64_t increment_high, increment_low; /* the PCG64 increment (odd), 128 bits */
    uint64_t seed;                          /* the SeedSequence's entropy, for spawning */
    uint32_t spawn_key[QCS_RANDOM_MAX_SPAWN_DEPTH];
    uint32_t spawn_depth;                   /* the length of the spawn key */
} QcsRandom;

/* ----------------------------------------------------------------------------------------- SeedSequence */
#define QCS_SEEDSEQ_POOL_SIZE 4
#define QCS_SEEDSEQ_INIT_A 0x43b0d7e5u
#define QCS_SEEDSEQ_MULT_A 0x931e8875u
#define QCS_SEEDSEQ_INIT_B 0x8b51f9ddu
#define QCS_SEEDSEQ_MULT_B 0x58f38dedu
#define QCS_SEEDSEQ_MIX_MULT_L 0xca01f9ddu
#define QCS_SEEDSEQ_MIX_MULT_R 0x4973f715u
#define QCS_SEEDSEQ_XSHIFT 16

static inline uint32_t qcs_seedseq_hashmix(uint32_t value, uint32_t *hash_const) {
    value ^= *hash_const;
    *hash_const *= QCS_SEEDSEQ_MULT_A;
    value *= *hash_const;
    return value ^ (value >> QCS_SEEDSEQ_XSHIFT);
}

static inline uint32_t qcs_seedseq_mix(uint32_t x, uint32_t y) {
    uint32_t result = QCS_SEEDSEQ_MIX_MULT_L * x - QCS_SEEDSEQ_MIX_MULT_R * y;
    return result ^ (result >> QCS_SEEDSEQ_XSHIFT);
}

/* the pool of SeedSequence(seed, spawn_key=key[:depth]) */
static inline void qcs_seedseq_pool(uint64_t seed, const uint32_t *key, uint32_t depth,
                             uint32_t pool[QCS_SEEDSEQ_POOL_SIZE]) {
    uint32_t entropy[QCS_SEEDSEQ_POOL_SIZE + QCS_RANDOM_MAX_SPAWN_DEPTH];
    size_t n = 0, i, src, dst;
    uint32_t hash_const = QCS_SEEDSEQ_INIT_A;
    entropy[n++] = (uint32_t)seed; /* 0 is one word too */
    if (seed >> 32) entropy[n++] = (uint32_t)(seed >> 32);
    if (depth > 0)
        while (n < QCS_SEEDSEQ_POOL_SIZE) entropy[n++] = 0;
    for (i = 0; i < depth; i++) entropy[n++] = key[i];
    for (i = 0; i < QCS_SEEDSEQ_POOL_SIZE; i++)
        pool[i] = qcs_seedseq_hashmix(i < n ? entropy[i] : 0u, &hash_const);
    for (src = 0; src < QCS_SEEDSEQ_POOL_SIZE; src++)
        for (dst = 0; dst < QCS_SEEDSEQ_POOL_SIZE; dst++)
            if (src != dst) pool[dst] = qcs_seedseq_mix(pool[dst], qcs_seedseq_hashmix(pool[src], &hash_const));
    for (src = QCS_SEEDSEQ_POOL_SIZE; src < n; src++)
        for (dst = 0; dst < QCS_SEEDSEQ_POOL_SIZE; dst++)
            pool[dst] = qcs_seedseq_mix(pool[dst], qcs_seedseq_hashmix(entropy[src], &hash_const));
}

/* SeedSequence.generate_state(n_words, np.uint64) */
static inline void qcs_seedseq_generate_state(const uint32_t pool[QCS_SEEDSEQ_POOL_SIZE], size_t n_words,
                                       uint64_t *out) {
    uint32_t hash_const = QCS_SEEDSEQ_INIT_B;
    size_t i;
    for (i = 0; i < 2 * n_words; i++) {
        uint32_t value = pool[i % QCS_SEEDSEQ_POOL_SIZE] ^ hash_const;
        hash_const *= QCS_SEEDSEQ_MULT_B;
        value *= hash_const;
        value ^= value >> QCS_SEEDSEQ_XSHIFT;
        if (i % 2 == 0)
            out[i / 2] = value; /* little-endian pairs of 32-bit words */
        else
            out[i / 2] |= (uint64_t)value << 32;
    }
}

/* ------------------------------------------------------------------------------------------------ PCG64 */
#define QCS_PCG64_MULTIPLIER_HIGH 2549297995355413924ull
#define QCS_PCG64_MULTIPLIER_LOW 4865540595714422341ull

/* state = state * multiplier + increment (mod 2^128) */
static inline void qcs_pcg64_step(QcsRandom *g) {
#if QCS_RANDOM_INT128
    qcs_random_u128 state = ((qcs_random_u128)g->state_high << 64) | g->state_low;
    const qcs_random_u128 multiplier = ((qcs_random_u128)QCS_PCG64_MULTIPLIER_HIGH << 64) | QCS_PCG64_MULTIPLIER_LOW;
    const qcs_random_u128 increment = ((qcs_random_u128)g->increment_high << 64) | g->increment_low;
    state = state * multiplier + increment;
    g->state_high = (uint64_t)(state >> 64);
    g->state_low = (uint64_t)state;
#else
    /* the low 128 bits of the product: the full 64x64 product of the low halves plus the two cross terms'
     * low halves in the high word */
    const uint64_t a = g->state_low, b = QCS_PCG64_MULTIPLIER_LOW;
    const uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const uint64_t middle = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    uint64_t low = (middle << 32) | (p00 & 0xffffffffu);
    uint64_t high = p11 + (p01 >> 32) + (p10 >> 32) + (middle >> 32);
    high += g->state_high * QCS_PCG64_MULTIPLIER_LOW + g->state_low * QCS_PCG64_MULTIPLIER_HIGH;
    low += g->increment_low;
    high += g->increment_high + (low < g->increment_low);
    g->state_high = high;
    g->state_low = low;
#endif
}

static inline uint64_t qcs_random_next_uint64(QcsRandom *g) {
    uint64_t value;
    unsigned rotation;
    qcs_pcg64_step(g);
    value = g->state_high ^ g->state_low; /* XSL-RR */
    rotation = (unsigned)(g->state_high >> 58);
    return (value >> rotation) | (value << ((64u - rotation) & 63u));
}

/* numpy's pcg64_set_seed: srandom_r(state, increment) of PCG */
static inline void qcs_pcg64_set_seed(QcsRandom *g, const uint64_t words[4]) {
    g->state_high = 0;
    g->state_low = 0;
    g->increment_high = (words[2] << 1) | (words[3] >> 63);
    g->increment_low = (words[3] << 1) | 1u;
    qcs_pcg64_step(g);
    g->state_low += words[1];
    g->state_high += words[0] + (g->state_low < words[1]);
    qcs_pcg64_step(g);
}

static inline void qcs_random_from_seed_sequence(QcsRandom *g, uint64_t seed, const uint32_t *key, uint32_t depth) {
    uint32_t pool[QCS_SEEDSEQ_POOL_SIZE];
    uint64_t words[4];
    uint32_t i;
    qcs_seedseq_pool(seed, key, depth, pool);
    qcs_seedseq_generate_state(pool, 4, words);
    qcs_pcg64_set_seed(g, words);
    g->seed = seed;
    for (i = 0; i < QCS_RANDOM_MAX_SPAWN_DEPTH; i++) g->spawn_key[i] = i < depth ? key[i] : 0u;
    g->spawn_depth = depth;
}

/* ---------------------------------------------------------------------------------------------- the API */
static inline void qcs_random_seed(QcsRandom *g, uint64_t seed) { qcs_random_from_seed_sequence(g, seed, NULL, 0); }

/* children[i] = the generator of the parent's SeedSequence's child i (spawn key + (i,)), i = 0 .. n-1;
 * 0, or -1 (nothing written) when the parent's spawn key is QCS_RANDOM_MAX_SPAWN_DEPTH long already */
static inline int qcs_random_spawn(const QcsRandom *parent, size_t n, QcsRandom *children) {
    uint32_t key[QCS_RANDOM_MAX_SPAWN_DEPTH];
    uint32_t depth = parent->spawn_depth, j;
    size_t i;
    if (depth >= QCS_RANDOM_MAX_SPAWN_DEPTH) return -1;
    for (j = 0; j < depth; j++) key[j] = parent->spawn_key[j];
    for (i = 0; i < n; i++) {
        key[depth] = (uint32_t)i; /* numpy counts children in uint32 */
        qcs_random_from_seed_sequence(&children[i], parent->seed, key, depth + 1);
    }
    return 0;
}

static inline double qcs_random_next_double(QcsRandom *g) {
    return (double)(qcs_random_next_uint64(g) >> 11) * (1.0 / 9007199254740992.0);
}

static inline double qcs_random_standard_normal(QcsRandom *g) {
    for (;;) {
        uint64_t r = qcs_random_next_uint64(g);
        const int strip = (int)(r & 0xff);
        const int negative = (int)((r >> 8) & 1u);
        const uint64_t magnitude = (r >> 9) & 0x000fffffffffffffull;
        double x = (double)magnitude * qcs_ziggurat_normal_w[strip];
        if (negative) x = -x;
        if (magnitude < qcs_ziggurat_normal_k[strip]) return x; /* inside the strip's core: 98.5 % of draws */
        if (strip == 0) {
            /* the tail beyond r: 1 - u, never 0, under the logarithms */
            for (;;) {
                const double xx = -QCS_ZIGGURAT_NORMAL_INV_R * log1p(-qcs_random_next_double(g));
                const double yy = -log1p(-qcs_random_next_double(g));
                if (yy + yy > xx * xx)
                    return ((magnitude >> 8) & 1u) ? -(QCS_ZIGGURAT_NORMAL_R + xx) : QCS_ZIGGURAT_NORMAL_R + xx;
            }
        }
        /* the wedge between the strip's core and the density */
        if ((qcs_ziggurat_normal_f[strip - 1] - qcs_ziggurat_normal_f[strip]) * qcs_random_next_double(g) +
                qcs_ziggurat_normal_f[strip] <
            exp(-0.5 * x * x))
            return x;
    }
}

static inline double qcs_random_normal(QcsRandom *g, double loc, double scale) {
    return loc + scale * qcs_random_standard_normal(g);
}

#endif
