//! Runtime dispatch of the lane kernels to the widest vector instruction set the CPU has.
//!
//! The kernels in [`super::lanes`] are ordinary generic Rust without branches in their inner
//! loops; each is compiled once per instruction set below by wrapping it in a function with
//! `#[target_feature]`, inside which the compiler inlines and vectorizes it (4 `f64` lanes with
//! AVX2, 8 with AVX-512, twice as many `f32`). No intrinsics, so the arithmetic is the same
//! IEEE operations in every version: no fused multiply-add is formed (Rust never contracts
//! `a * b + c`), and every version gives the scalar path's bits.
//!
//! # Safety
//! This module holds the crate's only `unsafe`: calling a `#[target_feature]` function is
//! undefined behaviour on a CPU without the feature. A [`Kernels`] value can only be made for
//! an instruction set the running CPU was detected to have ([`Kernels::new`] checks with
//! `is_x86_feature_detected!`, [`Kernels::best`] picks among those), and every `unsafe` call
//! below is on the instruction set of `self`.
//!
//! Without `std` there is no runtime detection: only the instruction sets the build enables
//! (`-C target-feature`, `-C target-cpu`) are used.
#![allow(unsafe_code)]

use super::{EulerOutput, lanes};
use crate::davenport::DavenportSolver;
use crate::euler::Convention;
use crate::outcome::Kind;
use crate::tolerance::Tolerances;
use nalgebra::RealField;

/// An instruction set the batch kernels are compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Isa {
    /// What the build targets without extra features: SSE2 on x86-64, NEON on aarch64.
    Baseline,
    /// x86-64 with AVX2 and FMA (Haswell, Zen 1 and later): 4 `f64` lanes.
    Avx2,
    /// x86-64 with AVX-512 F, VL and DQ (Skylake-SP, Zen 4 and later): 8 `f64` lanes.
    Avx512,
}

impl Isa {
    /// Every instruction set, narrowest first.
    pub const ALL: [Isa; 3] = [Isa::Baseline, Isa::Avx2, Isa::Avx512];

    /// Its name: `baseline`, `avx2`, `avx512`.
    pub const fn name(self) -> &'static str {
        match self {
            Isa::Baseline => "baseline",
            Isa::Avx2 => "avx2",
            Isa::Avx512 => "avx512",
        }
    }

    /// Whether the running CPU has it.
    pub fn is_available(self) -> bool {
        match self {
            Isa::Baseline => true,
            #[cfg(all(target_arch = "x86_64", feature = "std"))]
            Isa::Avx2 => {
                std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
            }
            #[cfg(all(target_arch = "x86_64", feature = "std"))]
            Isa::Avx512 => {
                std::is_x86_feature_detected!("avx512f")
                    && std::is_x86_feature_detected!("avx512vl")
                    && std::is_x86_feature_detected!("avx512dq")
            }
            #[cfg(not(all(target_arch = "x86_64", feature = "std")))]
            _ => false,
        }
    }
}

/// The batch kernels for one instruction set the running CPU has: proof that it has it (see
/// the module's safety argument). [`Kernels::best`] is what the batch entry points use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Kernels {
    isa: Isa,
}

impl Kernels {
    /// The kernels for `isa`, if the running CPU has it.
    pub fn new(isa: Isa) -> Option<Self> {
        isa.is_available().then_some(Kernels { isa })
    }

    /// The widest instruction set the running CPU has.
    pub fn best() -> Self {
        let isa = Isa::ALL
            .into_iter()
            .rev()
            .find(|isa| isa.is_available())
            .unwrap_or(Isa::Baseline);
        Kernels { isa }
    }

    /// The instruction set.
    pub fn isa(&self) -> Isa {
        self.isa
    }

    /// [`super::euler_each`] on these kernels (lengths and tolerances checked by the caller).
    pub(super) fn euler<T: RealField + Copy, O: EulerOutput<T>>(
        &self,
        conv: Convention,
        rotations: &[[T; 9]],
        tol: &Tolerances<T>,
        out: &mut [O],
        kinds: &mut [Kind],
    ) {
        match self.isa {
            // SAFETY: `self` exists only for an instruction set the CPU has (module docs).
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe { avx512::euler(conv, rotations, tol, out, kinds) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            Isa::Avx2 => unsafe { avx2::euler(conv, rotations, tol, out, kinds) },
            _ => lanes::euler(conv, rotations, tol, out, kinds),
        }
    }

    /// [`super::euler_quaternions_each`] on these kernels.
    pub(super) fn euler_quaternions<T: RealField + Copy, O: EulerOutput<T>>(
        &self,
        conv: Convention,
        quaternions: &[[T; 4]],
        scalar_first: bool,
        tol: &Tolerances<T>,
        out: &mut [O],
        kinds: &mut [Kind],
    ) {
        let q = quaternions;
        match self.isa {
            // SAFETY: `self` exists only for an instruction set the CPU has (module docs).
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe {
                avx512::euler_quaternions(conv, q, scalar_first, tol, out, kinds)
            },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            Isa::Avx2 => unsafe { avx2::euler_quaternions(conv, q, scalar_first, tol, out, kinds) },
            _ => lanes::euler_quaternions(conv, q, scalar_first, tol, out, kinds),
        }
    }

    /// [`super::davenport_each`] on these kernels.
    pub(super) fn davenport<T: RealField + Copy>(
        &self,
        solver: &DavenportSolver<T>,
        rotations: &[[T; 9]],
        out: &mut [[[T; 3]; 2]],
        kinds: &mut [Kind],
        residuals: &mut [T],
    ) {
        match self.isa {
            // SAFETY: `self` exists only for an instruction set the CPU has (module docs).
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe { avx512::davenport(solver, rotations, out, kinds, residuals) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above.
            Isa::Avx2 => unsafe { avx2::davenport(solver, rotations, out, kinds, residuals) },
            _ => lanes::davenport(solver, rotations, out, kinds, residuals),
        }
    }
}

/// Asks the CPU to bring the cache line holding `item` into the cache ahead of its use (the
/// kernels fetch the next block's memory while a block computes, see `lanes::Ahead`). A hint
/// only: no effect on any result; a no-op where there is no prefetch instruction.
#[inline(always)]
pub(super) fn prefetch_at<T>(item: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch never faults and accesses no memory architecturally, whatever the
    // address (the kernels pass the cache lines their next block's items touch). SSE, which
    // has `prefetcht0`, is part of baseline x86-64.
    unsafe {
        core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(item.cast::<i8>())
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = item;
}

/// The kernels compiled for one instruction set: each wrapper only enables the features and
/// inlines the generic kernel.
macro_rules! compiled_for {
    ($name:ident, $features:literal) => {
        #[cfg(target_arch = "x86_64")]
        mod $name {
            use super::*;

            #[target_feature(enable = $features)]
            pub(super) fn euler<T: RealField + Copy, O: EulerOutput<T>>(
                conv: Convention,
                rotations: &[[T; 9]],
                tol: &Tolerances<T>,
                out: &mut [O],
                kinds: &mut [Kind],
            ) {
                lanes::euler(conv, rotations, tol, out, kinds)
            }

            #[target_feature(enable = $features)]
            pub(super) fn euler_quaternions<T: RealField + Copy, O: EulerOutput<T>>(
                conv: Convention,
                quaternions: &[[T; 4]],
                scalar_first: bool,
                tol: &Tolerances<T>,
                out: &mut [O],
                kinds: &mut [Kind],
            ) {
                lanes::euler_quaternions(conv, quaternions, scalar_first, tol, out, kinds)
            }

            #[target_feature(enable = $features)]
            pub(super) fn davenport<T: RealField + Copy>(
                solver: &DavenportSolver<T>,
                rotations: &[[T; 9]],
                out: &mut [[[T; 3]; 2]],
                kinds: &mut [Kind],
                residuals: &mut [T],
            ) {
                lanes::davenport(solver, rotations, out, kinds, residuals)
            }
        }
    };
}

compiled_for!(avx2, "avx2,fma");
compiled_for!(avx512, "avx512f,avx512vl,avx512dq");
