//! Run-time choice of the instruction set of the cell loops (fused collide–stream kernel and
//! moments pass): [`Simd`], and the copy it selects on this CPU.

/// Which compiled copy of the cell loops (the fused collide–stream kernel of
/// [`Solver::step`](crate::Solver::step) and the moments pass of
/// [`Solver::compute_macroscopic`](crate::Solver::compute_macroscopic)) a
/// [`Solver`](crate::Solver) runs; set with [`Solver::with_simd`](crate::Solver::with_simd),
/// read back with [`Solver::kernel_isa`](crate::Solver::kernel_isa).
///
/// # Why
/// The cell loops use `f64::mul_add` (equilibrium, collision, Guo source). Compiled for the
/// x86-64 baseline (SSE2: what a crate gets without `-C target-cpu` or `-C target-feature`), a
/// fused multiply–add is not an instruction but a call of the math library's `fma`, one value at
/// a time, and the loop is no longer vectorised: several times slower (measured in the
/// workspace's docs/performance.md, "Builds without target-cpu=native"). [`Simd::Auto`], the
/// default, detects AVX2 and FMA once and runs a second copy of the loops compiled with those
/// features (`vfmadd…pd` on 256-bit vectors), so that a plain `cargo build --release` runs as fast
/// as a `-C target-cpu=native` build (measured on an AVX2 CPU: 0.97–0.98 of its speed, within the
/// noise, against 0.13 without the dispatch). Nothing is to be configured. Not covered: 512-bit
/// vectors, which only a build for an AVX-512 CPU uses (`-C target-cpu=native -C
/// target-feature=-prefer-256-bit`, as the capillary workspace builds).
///
/// # Results do not depend on the choice
/// Every copy is compiled from the same source: the formulas are unchanged and nothing is
/// reassociated (Rust neither contracts `a * b + c` into a fused operation nor reorders
/// floating-point operations unless the source says so), and `mul_add` is the correctly rounded
/// fused multiply–add round(a·b + c) of IEEE 754 whether it is the hardware `vfmadd` or the math
/// library's `fma`. Populations and moments are therefore bitwise identical between
/// [`Simd::Auto`] and [`Simd::Baseline`] (tested in `tests/simd_dispatch.rs`); only the speed
/// differs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum Simd {
    /// The widest copy the running CPU supports, detected once when the solver is built (or the
    /// choice is changed): on x86-64 with AVX2 and FMA a copy compiled with those features,
    /// unless the build's own target features already include them (e.g. `-C
    /// target-cpu=native` on such a CPU), in which case the build's copy is that copy. Cost: one
    /// CPU-feature query per solver (cached by the standard library) and one well-predicted
    /// branch per lattice row. Other CPUs and architectures run the build's copy.
    #[default]
    Auto,
    /// Always the copy compiled for the build's own target features (the x86-64 baseline SSE2
    /// unless the build sets `-C target-cpu` or `-C target-feature`). Without FMA in those
    /// features each `mul_add` is a math-library call and the loops are several times slower
    /// (docs/performance.md); for comparisons and for ruling the dispatch out.
    Baseline,
}

/// The copy of the cell loops actually selected. `Avx2Fma` is only constructed by
/// [`Isa::select`], after the CPU reported both AVX2 and FMA: the kernel's `unsafe` calls of the
/// feature-enabled entries rely on that.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Isa {
    /// The build's own target features.
    Baseline,
    /// Entries compiled with `#[target_feature(enable = "avx2,fma")]`; the CPU has both.
    #[cfg(target_arch = "x86_64")]
    Avx2Fma,
}

/// Whether the build's own target features already include AVX2 and FMA (then the baseline copy
/// is the AVX2 + FMA copy, and `Auto` keeps it rather than calling a second, identical one).
const STATIC_AVX2_FMA: bool = cfg!(all(target_feature = "avx2", target_feature = "fma"));

impl Isa {
    /// The copy to run for `simd` on this CPU.
    pub(crate) fn select(simd: Simd) -> Self {
        match simd {
            Simd::Baseline => Isa::Baseline,
            Simd::Auto => {
                #[cfg(target_arch = "x86_64")]
                if !STATIC_AVX2_FMA
                    && std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("fma")
                {
                    return Isa::Avx2Fma;
                }
                Isa::Baseline
            }
        }
    }

    /// The instruction set the selected copy is compiled for, for provenance: `"avx2+fma"` for
    /// the dispatched copy; for the build's copy `"avx512f+fma"`, `"avx2+fma"` or `"fma"` when the
    /// build's target features include them, else `"baseline"` (x86-64: SSE2, `mul_add` a
    /// math-library call).
    pub(crate) fn name(self) -> &'static str {
        match self {
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2Fma => "avx2+fma",
            Isa::Baseline => {
                if cfg!(all(target_feature = "avx512f", target_feature = "fma")) {
                    "avx512f+fma"
                } else if STATIC_AVX2_FMA {
                    "avx2+fma"
                } else if cfg!(target_feature = "fma") {
                    "fma"
                } else {
                    "baseline"
                }
            }
        }
    }
}
