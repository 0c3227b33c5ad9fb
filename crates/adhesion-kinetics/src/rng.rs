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
//! save, only the seed.
//!
//! The uniform variate is `u = (w >> 11) · 2⁻⁵³ ∈ [0, 1)`: the top 53 bits of the word, exact in `f64`,
//! written out here rather than taken from a library distribution so that the mapping is portable and
//! documented. An event of probability `P` happens when `u < P`, so `P = 0` never fires and `P = 1` always does.
//!
//! Streams with the top bit set (`id ≥ 2⁶³`) are reserved for the seeded random ligand pattern
//! ([`crate::LigandPattern::Random`]), so kinetics draws (ids below 2⁶³ in practice) never reuse them.

use rand::{Rng, SeedableRng};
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
/// Holds no state that matters between calls (seeking resets the position), so it can be recreated from the
/// seed at any time. Creating one costs a key expansion of 32 bytes, no heap allocation.
#[derive(Clone, Debug)]
pub struct CounterRng {
    rng: ChaCha8Rng,
}

impl CounterRng {
    /// Generator keyed by `ChaCha8Rng::seed_from_u64(seed)`.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// The 64-bit word for `(stream, step)`: the `step`-th `next_u64()` of stream `stream`.
    #[inline]
    pub fn word(&mut self, stream: u64, step: u64) -> u64 {
        self.rng.set_stream(stream);
        self.rng.set_word_pos(u128::from(step) * WORDS_PER_STEP);
        self.rng.next_u64()
    }

    /// Uniform variate in `[0, 1)` for `(stream, step)`: [`unit_interval`] of [`CounterRng::word`].
    #[inline]
    pub fn uniform(&mut self, stream: u64, step: u64) -> f64 {
        unit_interval(self.word(stream, step))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Golden values from /work/shared/deps.md: ChaCha8, seed 42, stream 7, first three u64 outputs.
    const GOLDEN: [u64; 3] = [
        2370525664269707216,
        6019739031913071421,
        11352947354031309824,
    ];

    #[test]
    fn chacha8_seed42_stream7_matches_pinned_golden_values() {
        let mut seq = ChaCha8Rng::seed_from_u64(42);
        seq.set_stream(7);
        for (i, g) in GOLDEN.iter().enumerate() {
            assert_eq!(
                seq.next_u64(),
                *g,
                "sequential ChaCha8 output {i} differs from deps.md golden value"
            );
        }
        let mut c = CounterRng::new(42);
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
        let mut c = CounterRng::new(2024);
        // Interleave another stream to show no state leaks between calls.
        for step in (0..300u64).rev().step_by(7).chain((0..300).step_by(3)) {
            let _ = c.word(5, step + 1);
            assert_eq!(c.word(123, step), words[step as usize], "step {step}");
        }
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
