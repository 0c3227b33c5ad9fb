//! Counter-based random draws: the number used by ligand `id` at step `n` is a pure function of
//! `(seed, id, n)`.
//!
//! # Scheme
//!
//! The generator is ChaCha8 ([`rand_chacha::ChaCha8Rng`]) keyed by `ChaCha8Rng::seed_from_u64(seed)`. The
//! ligand id selects the ChaCha stream (`set_stream(id)`, 2⁶⁴ independent streams per key) and the step
//! selects the position in that stream (`set_word_pos(WORDS_PER_STEP · n)`, i.e. two 32-bit words = one
//! `u64` per step). The 64-bit word drawn for `(seed, id, n)` is therefore the `n`-th `next_u64()` output of a
//! fresh `ChaCha8Rng::seed_from_u64(seed)` with `set_stream(id)`, whatever was drawn before, by whichever
//! thread, in whichever order. This is what makes histories independent of the processing order and of the
//! thread count, and what lets a restored checkpoint continue identically: there is no generator state to
//! save, only the kinetics seed.
//!
//! [`CounterRng`] computes just the ChaCha8 block that holds the word (about 30 ns a draw here), bitwise equal to
//! seeking a `ChaCha8Rng` (tested), instead of the four blocks a `ChaCha8Rng` refills after every seek.
//!
//! The uniform variate is `u = (w >> 11) · 2⁻⁵³ ∈ [0, 1)`: the top 53 bits of the word, exact in `f64`,
//! written out here rather than taken from a library distribution so that the mapping is portable and
//! documented. An event of probability `P` happens when `u < P`, so `P = 0` never fires and `P = 1` always does.
//!
//! Streams with the top bit set (`id ≥ 2⁶³`) are reserved for the seeded random ligand pattern
//! ([`crate::LigandPattern::Random`]), so kinetics draws (ligand ids must be below 2⁶³, checked by [`crate::BondPopulation::new`]) never reuse them.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Number of 32-bit ChaCha words consumed per (ligand, step): one `u64`.
pub const WORDS_PER_STEP: u128 = 2;

/// First stream reserved for the random ligand pattern (`2⁶³`); kinetics uses the ligand id as stream.
pub const PATTERN_STREAM_BASE: u64 = 1 << 63;

/// Maps a 64-bit word to a uniform variate in `[0, 1)` from its top 53 bits: `u = (w >> 11) · 2⁻⁵³`.
#[inline]
pub fn unit_interval(word: u64) -> f64 {
    const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
    (word >> 11) as f64 * SCALE
}

/// A seekable view of the ChaCha8 key `seed`: draws for any `(stream, step)` in any order.
///
/// The key is `ChaCha8Rng::seed_from_u64(seed).get_seed()`. A draw computes the single 64-byte ChaCha8 block
/// that holds the word (block `step / 8` of stream `stream`, words `2(step mod 8)` and `2(step mod 8) + 1`,
/// low word first), with the 8-round ChaCha function (Bernstein 2008; state layout: 4 constant words, 8 key
/// words, 64-bit block counter, 64-bit stream id). That is a quarter of the work of seeking a
/// [`ChaCha8Rng`], which always refills four blocks; the tests check that the words are bitwise those of
/// `ChaCha8Rng` with `set_stream(stream)` and `set_word_pos(2·step)`, including pinned golden values
/// of ChaCha8. Holds only the key: no state between calls, `Copy`, no heap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CounterRng {
    key: [u32; 8],
}

/// "expand 32-byte k".
const CHACHA_CONSTANTS: [u32; 4] = [0x6170_7865, 0x3320_646e, 0x7962_2d32, 0x6b20_6574];

#[inline(always)]
fn quarter_round(x: &mut [u32; 16], a: usize, b: usize, c: usize, d: usize) {
    x[a] = x[a].wrapping_add(x[b]);
    x[d] = (x[d] ^ x[a]).rotate_left(16);
    x[c] = x[c].wrapping_add(x[d]);
    x[b] = (x[b] ^ x[c]).rotate_left(12);
    x[a] = x[a].wrapping_add(x[b]);
    x[d] = (x[d] ^ x[a]).rotate_left(8);
    x[c] = x[c].wrapping_add(x[d]);
    x[b] = (x[b] ^ x[c]).rotate_left(7);
}

impl CounterRng {
    /// Generator keyed by `ChaCha8Rng::seed_from_u64(seed)`.
    pub fn new(seed: u64) -> Self {
        let bytes = ChaCha8Rng::seed_from_u64(seed).get_seed();
        let mut key = [0u32; 8];
        for (k, chunk) in key.iter_mut().zip(bytes.chunks_exact(4)) {
            *k = u32::from_le_bytes([chunk[0], chunk[1], chunk[2], chunk[3]]);
        }
        Self { key }
    }

    /// ChaCha8 output block `block` of stream `stream` (16 words).
    #[inline]
    fn block(&self, stream: u64, block: u64) -> [u32; 16] {
        let k = &self.key;
        let input = [
            CHACHA_CONSTANTS[0],
            CHACHA_CONSTANTS[1],
            CHACHA_CONSTANTS[2],
            CHACHA_CONSTANTS[3],
            k[0],
            k[1],
            k[2],
            k[3],
            k[4],
            k[5],
            k[6],
            k[7],
            block as u32,
            (block >> 32) as u32,
            stream as u32,
            (stream >> 32) as u32,
        ];
        let mut x = input;
        for _ in 0..4 {
            // One double round: columns, then diagonals.
            quarter_round(&mut x, 0, 4, 8, 12);
            quarter_round(&mut x, 1, 5, 9, 13);
            quarter_round(&mut x, 2, 6, 10, 14);
            quarter_round(&mut x, 3, 7, 11, 15);
            quarter_round(&mut x, 0, 5, 10, 15);
            quarter_round(&mut x, 1, 6, 11, 12);
            quarter_round(&mut x, 2, 7, 8, 13);
            quarter_round(&mut x, 3, 4, 9, 14);
        }
        for (o, i) in x.iter_mut().zip(input) {
            *o = o.wrapping_add(i);
        }
        x
    }

    /// The 64-bit word for `(stream, step)`: the `step`-th `next_u64()` of `ChaCha8Rng` stream `stream`.
    #[inline]
    pub fn word(&self, stream: u64, step: u64) -> u64 {
        let words_per_block = (16 / WORDS_PER_STEP) as u64;
        let b = self.block(stream, step / words_per_block);
        let i = (step % words_per_block) as usize * WORDS_PER_STEP as usize;
        u64::from(b[i]) | (u64::from(b[i + 1]) << 32)
    }

    /// Uniform variate in `[0, 1)` for `(stream, step)`: [`unit_interval`] of [`CounterRng::word`].
    #[inline]
    pub fn uniform(&self, stream: u64, step: u64) -> f64 {
        unit_interval(self.word(stream, step))
    }

    /// [`CounterRng::uniform`] through a one-block cache: one ChaCha8 block serves 8 consecutive steps of a
    /// stream, so a ligand drawing once per step computes one block every 8 steps instead of every step. The
    /// cache is keyed by the generator's key, the stream and the block index, so the value is
    /// [`CounterRng::uniform`]'s whatever the cache held.
    #[inline]
    pub(crate) fn uniform_cached(&self, cache: &mut CachedBlock, stream: u64, step: u64) -> f64 {
        let words_per_block = (16 / WORDS_PER_STEP) as u64;
        let block = step / words_per_block;
        let words = match cache {
            Some(c) if c.key == self.key && c.stream == stream && c.block == block => &c.words,
            _ => {
                let words = self.block(stream, block);
                &cache
                    .insert(BlockEntry {
                        key: self.key,
                        stream,
                        block,
                        words,
                    })
                    .words
            }
        };
        let i = (step % words_per_block) as usize * WORDS_PER_STEP as usize;
        unit_interval(u64::from(words[i]) | (u64::from(words[i + 1]) << 32))
    }
}

/// The last ChaCha8 block one stream drew ([`CounterRng::uniform_cached`]).
#[derive(Clone, Debug)]
pub(crate) struct BlockEntry {
    key: [u32; 8],
    stream: u64,
    block: u64,
    words: [u32; 16],
}

/// A cache slot of [`CounterRng::uniform_cached`] (empty: `None`).
pub(crate) type CachedBlock = Option<BlockEntry>;

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    /// Pinned golden values of rand_chacha's ChaCha8Rng: ChaCha8, seed 42, stream 7, first three u64 outputs.
    const GOLDEN: [u64; 3] = [
        2370525664269707216,
        6019739031913071421,
        11352947354031309824,
    ];

    /// The cached draw equals the uncached one for any order of streams, steps and generators through one slot.
    #[test]
    fn cached_uniform_equals_uniform() {
        let (a, b) = (CounterRng::new(42), CounterRng::new(43));
        let mut slot: CachedBlock = None;
        let mut hits = 0;
        let mut state = 7u64;
        for n in 0..2000u64 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            // mostly consecutive steps of one stream (the kinetics' pattern), sometimes a jump, a new stream or seed
            let (rng, stream, step) = match state >> 60 {
                0 => (&b, 3, n),
                1 => (&a, 9, n),
                2 => (&a, 3, n.saturating_sub(40)),
                _ => (&a, 3, n),
            };
            let before = slot.as_ref().map(|e| (e.key, e.stream, e.block));
            let v = rng.uniform_cached(&mut slot, stream, step);
            if before == slot.as_ref().map(|e| (e.key, e.stream, e.block)) {
                hits += 1;
            }
            assert_eq!(
                v.to_bits(),
                rng.uniform(stream, step).to_bits(),
                "draw {n}: stream {stream}, step {step}"
            );
        }
        assert!(hits > 1000, "the cache served only {hits} of 2000 draws");
    }

    #[test]
    fn chacha8_seed42_stream7_matches_pinned_golden_values() {
        let mut seq = ChaCha8Rng::seed_from_u64(42);
        seq.set_stream(7);
        for (i, g) in GOLDEN.iter().enumerate() {
            assert_eq!(
                seq.next_u64(),
                *g,
                "sequential ChaCha8 output {i} differs from the pinned golden value"
            );
        }
        let c = CounterRng::new(42);
        // Seeked in reverse order: the counter scheme must give the same words.
        for (i, g) in GOLDEN.iter().enumerate().rev() {
            assert_eq!(
                c.word(7, i as u64),
                *g,
                "seeked word (stream 7, step {i}) differs from golden value"
            );
        }
    }

    #[test]
    fn seeked_words_equal_the_sequential_stream_in_any_order() {
        let mut seq = ChaCha8Rng::seed_from_u64(2024);
        seq.set_stream(123);
        let words: Vec<u64> = (0..300).map(|_| seq.next_u64()).collect();
        let c = CounterRng::new(2024);
        // Interleave another stream to show no state leaks between calls.
        for step in (0..300u64).rev().step_by(7).chain((0..300).step_by(3)) {
            let _ = c.word(5, step + 1);
            assert_eq!(c.word(123, step), words[step as usize], "step {step}");
        }
    }

    #[test]
    fn single_block_words_equal_seeked_chacha8rng_for_random_triples() {
        // Reference: rand_chacha's ChaCha8Rng seeked with set_stream / set_word_pos(2·step).
        let mut meta = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..2000 {
            let seed = meta.next_u64();
            let stream = meta.next_u64() >> (meta.next_u32() % 64);
            let step = meta.next_u64() >> (meta.next_u32() % 64);
            let mut r = ChaCha8Rng::seed_from_u64(seed);
            r.set_stream(stream);
            r.set_word_pos(u128::from(step) * WORDS_PER_STEP);
            let expected = r.next_u64();
            assert_eq!(
                CounterRng::new(seed).word(stream, step),
                expected,
                "seed {seed} stream {stream} step {step}"
            );
        }
        // The last step of the 64-bit block counter range.
        let mut r = ChaCha8Rng::seed_from_u64(3);
        r.set_stream(u64::MAX);
        r.set_word_pos(u128::from(u64::MAX) * WORDS_PER_STEP);
        assert_eq!(CounterRng::new(3).word(u64::MAX, u64::MAX), r.next_u64());
    }

    #[test]
    fn unit_interval_is_half_open_and_uses_53_bits() {
        assert_eq!(unit_interval(0), 0.0);
        assert!(unit_interval(u64::MAX) < 1.0);
        assert_eq!(unit_interval(u64::MAX), 1.0 - 2f64.powi(-53));
        assert_eq!(unit_interval(1 << 63), 0.5);
        // The low 11 bits are discarded.
        assert_eq!(unit_interval((1 << 63) | 0x7ff), 0.5);
    }
}
