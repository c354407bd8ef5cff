//! Slice-in, slice-out entry points for many inputs at once, with no allocation per item (the
//! Python package and the CLI's batch use them).
//!
//! Matrices are flat and row-major (`[T; 9]` for 3x3, `[T; 16]` for 4x4), as numpy and JSON
//! hold them. Every output slice must have the input's length. Each input is checked as the
//! single-item entry points check it; the first failing item stops the call with its index.
//!
//! The `*_each` entry points answer every item on its own instead: an item that fails its check
//! gets [`Kind::Invalid`] and NaN outputs, and the others are answered exactly as without it. They
//! run on vector kernels ([`Kernels`], dispatched at run time to the widest instruction set the
//! CPU has; [`Kernels::new`] forces one), which give the scalar path's kinds and bits; the
//! stop-at-the-first-error entry points of the same names without `_each` use them too.
//!
//! Each item has a [`Kind`]. For two-set outputs, a kind with a single solution (a double root,
//! the representative of a gimbal-lock family, the nearest solution of an unreachable input)
//! stores it in both slots. `residual` outputs hold the residual of unreachable inputs and of
//! gimbal locks (rounding at the default `gimbal_lock`, about the distance to the lock with a
//! loosened one: [`crate::GimbalLock::residual`]), and `0` for the other exact ones.

use crate::davenport::DavenportSolver;
use crate::error::{Error, Result};
use crate::euler::Convention;
use crate::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use crate::rotation::check_rotation_named;
use crate::screw::Screw;
use crate::three_c::{Joints, ThreeC};
use crate::tolerance::Tolerances;
use nalgebra::{Matrix3, Matrix4, Quaternion, RealField};

pub use crate::outcome::Kind;
pub use dispatch::{Isa, Kernels};

mod dispatch;
mod lanes;

/// What the Euler entry points store per item, chosen by the output slice's type: both sets
/// (`[[T; 3]; 2]`, `[primary, alternate]`) or the primary set alone (`[T; 3]`, what SciPy's
/// `Rotation.as_euler` returns; half the stores, and no copy for a caller that wants only it).
/// A gimbal lock's representative and an invalid item's NaN fill either form.
pub trait EulerOutput<T>: Copy + sealed::Sealed {
    /// The stored form of an item's two sets.
    fn from_sets(sets: [[T; 3]; 2]) -> Self;
}

impl<T: Copy> EulerOutput<T> for [[T; 3]; 2] {
    #[inline(always)]
    fn from_sets(sets: [[T; 3]; 2]) -> Self {
        sets
    }
}

impl<T: Copy> EulerOutput<T> for [T; 3] {
    #[inline(always)]
    fn from_sets(sets: [[T; 3]; 2]) -> Self {
        sets[0]
    }
}

mod sealed {
    /// Only the two forms of [`super::EulerOutput`].
    pub trait Sealed {}
    impl<T> Sealed for [[T; 3]; 2] {}
    impl<T> Sealed for [T; 3] {}
}

/// A batch failure: the index of the first failing item and what was wrong with it.
pub type BatchResult = core::result::Result<(), (usize, Error)>;

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(Error::LengthMismatch {
            what,
            expected,
            got,
        })
    }
}

/// The three outputs of a Davenport entry point have the input's length `n`.
fn check_davenport_lens<T>(
    n: usize,
    out: &[[[T; 3]; 2]],
    kinds: &[Kind],
    residuals: &[T],
) -> Result<()> {
    check_len("out", n, out.len())?;
    check_len("kinds", n, kinds.len())?;
    check_len("residuals", n, residuals.len())
}

fn lengths(what: &[(&'static str, usize)], n: usize) -> BatchResult {
    for (w, len) in what {
        check_len(w, n, *len).map_err(|e| (0, e))?;
    }
    Ok(())
}

fn matrix3<T: RealField + Copy>(m: &[T; 9]) -> Matrix3<T> {
    Matrix3::from_row_slice(m)
}

fn matrix4<T: RealField + Copy>(m: &[T; 16]) -> Matrix4<T> {
    Matrix4::from_row_slice(m)
}

/// Euler angles of row-major rotation matrices in one convention: `out[i] = [primary,
/// alternate]`, or the primary alone with `[T; 3]` outputs ([`EulerOutput`]; see
/// [`Convention::decompose`]). Stops at the first item that is not a rotation; [`euler_each`]
/// answers the others too.
pub fn euler<T: RealField + Copy, O: EulerOutput<T>>(
    conv: Convention,
    rotations: &[[T; 9]],
    tol: &Tolerances<T>,
    out: &mut [O],
    kinds: &mut [Kind],
) -> BatchResult {
    euler_each(conv, rotations, tol, out, kinds).map_err(|e| (0, e))?;
    let tol = tol.validate().map_err(|e| (0, e))?;
    first_invalid(kinds, |i| {
        check_rotation_named(&matrix3(&rotations[i]), "rotation matrix", &tol).err()
    })
}

/// The error of the first [`Kind::Invalid`] item, recomputed by the scalar check `error`.
fn first_invalid(kinds: &[Kind], error: impl Fn(usize) -> Option<Error>) -> BatchResult {
    match kinds.iter().position(|k| *k == Kind::Invalid) {
        Some(i) => Err((
            i,
            error(i).unwrap_or(Error::NonFinite {
                what: "input",
                index: 0,
            }),
        )),
        None => Ok(()),
    }
}

/// Euler angles of row-major rotation matrices, every item answered on its own: one that is not
/// a rotation gets [`Kind::Invalid`] and NaN angles. Fails only on slice lengths or tolerances.
/// Both sets or the primary alone, as the output's type says ([`EulerOutput`]):
///
/// ```
/// use dual_euler::batch::{self, Kind};
/// use dual_euler::{Convention, Tolerances};
/// let zxz = Convention::parse("ZXZ").unwrap();
/// let r = zxz.compose([0.1, 0.2, 0.3]);
/// let m: [f64; 9] = core::array::from_fn(|k| r[(k / 3, k % 3)]);
/// let tol = Tolerances::default();
/// let (mut primary, mut both, mut kinds) = ([[0.0; 3]], [[[0.0; 3]; 2]], [Kind::Invalid]);
/// batch::euler_each(zxz, &[m], &tol, &mut primary, &mut kinds).unwrap();
/// assert_eq!(kinds, [Kind::Regular]);
/// assert!(primary[0].iter().zip([0.1, 0.2, 0.3]).all(|(a, b)| (a - b).abs() < 1e-15));
/// batch::euler_each(zxz, &[m], &tol, &mut both, &mut kinds).unwrap();
/// assert_eq!(both[0][0], primary[0]);
/// ```
pub fn euler_each<T: RealField + Copy, O: EulerOutput<T>>(
    conv: Convention,
    rotations: &[[T; 9]],
    tol: &Tolerances<T>,
    out: &mut [O],
    kinds: &mut [Kind],
) -> Result<()> {
    Kernels::best().euler_each(conv, rotations, tol, out, kinds)
}

/// Euler angles of quaternions, stored `[x, y, z, w]` (SciPy's order) or, with `scalar_first`,
/// `[w, x, y, z]`; every item answered on its own (see [`euler_each`]): one that is not finite or
/// not of unit norm within `tol.unit_norm` gets [`Kind::Invalid`] and NaN angles.
pub fn euler_quaternions_each<T: RealField + Copy, O: EulerOutput<T>>(
    conv: Convention,
    quaternions: &[[T; 4]],
    scalar_first: bool,
    tol: &Tolerances<T>,
    out: &mut [O],
    kinds: &mut [Kind],
) -> Result<()> {
    Kernels::best().euler_quaternions_each(conv, quaternions, scalar_first, tol, out, kinds)
}

/// Davenport angles of row-major rotation matrices, every item answered on its own (see
/// [`euler_each`]; an invalid item's residual is NaN).
pub fn davenport_each<T: RealField + Copy>(
    solver: &DavenportSolver<T>,
    rotations: &[[T; 9]],
    out: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
    residuals: &mut [T],
) -> Result<()> {
    Kernels::best().davenport_each(solver, rotations, out, kinds, residuals)
}

/// Davenport angles of quaternions (`[x, y, z, w]`, or `[w, x, y, z]` when `scalar_first`),
/// every item answered on its own (see [`euler_quaternions_each`]): each as
/// [`DavenportSolver::decompose_quaternion`] answers it, bit for bit.
pub fn davenport_quaternions_each<T: RealField + Copy>(
    solver: &DavenportSolver<T>,
    quaternions: &[[T; 4]],
    scalar_first: bool,
    out: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
    residuals: &mut [T],
) -> Result<()> {
    Kernels::best().davenport_quaternions_each(
        solver,
        quaternions,
        scalar_first,
        out,
        kinds,
        residuals,
    )
}

/// A quaternion whose norm is within this many `eps` of 1 makes a matrix that is a rotation to
/// rounding (orthonormality deviation about twice the norm's, far under
/// [`crate::rotation`]'s 1024 `eps`), which the matrix kernels decompose as given, as
/// [`DavenportSolver::decompose_quaternion`] does. Other unit quaternions (within the
/// tolerance, not to rounding) go through the scalar path.
const QUATERNION_TO_ROUNDING_ULPS: f64 = 64.0;

impl Kernels {
    /// [`davenport_quaternions_each`] on these kernels: each quaternion becomes its matrix
    /// (`check_unit_quaternion`, then `to_rotation_matrix`, as the scalar path does), a block
    /// at a time, and the matrices go through the matrix kernels.
    pub fn davenport_quaternions_each<T: RealField + Copy>(
        &self,
        solver: &DavenportSolver<T>,
        quaternions: &[[T; 4]],
        scalar_first: bool,
        out: &mut [[[T; 3]; 2]],
        kinds: &mut [Kind],
        residuals: &mut [T],
    ) -> Result<()> {
        check_davenport_lens(quaternions.len(), out, kinds, residuals)?;
        let tol = solver.tolerances();
        let to_rounding = T::default_epsilon() * nalgebra::convert(QUATERNION_TO_ROUNDING_ULPS);
        let nan: T = nalgebra::convert(f64::NAN);
        const BLOCK: usize = 4 * lanes::BLOCK;
        let mut matrices = [[T::zero(); 9]; BLOCK];
        let mut scalar = [false; BLOCK];
        let mut units = [None; BLOCK];
        for (start, qs) in (0..).step_by(BLOCK).zip(quaternions.chunks(BLOCK)) {
            let n = qs.len();
            for (j, q) in qs.iter().enumerate() {
                let [w, x, y, z] = lanes::wxyz(q, scalar_first);
                let unit =
                    crate::rotation::check_unit_quaternion(&Quaternion::new(w, x, y, z), tol);
                units[j] = unit.ok();
                scalar[j] = units[j].is_some_and(|u| (u.norm() - T::one()).abs() > to_rounding);
                matrices[j] = match units[j] {
                    Some(u) if !scalar[j] => {
                        let r = u.to_rotation_matrix();
                        core::array::from_fn(|k| r[(k / 3, k % 3)])
                    }
                    // Invalid (the kernels say so), or answered below.
                    _ => [nan; 9],
                };
            }
            let range = start..start + n;
            let (o, k, r) = (
                &mut out[range.clone()],
                &mut kinds[range.clone()],
                &mut residuals[range],
            );
            self.davenport(solver, &matrices[..n], o, k, r);
            for j in (0..n).filter(|&j| scalar[j]) {
                if let Some(u) = units[j] {
                    (o[j], k[j], r[j]) = lanes::davenport_outcome(solver.decompose_quaternion(&u));
                }
            }
        }
        Ok(())
    }

    /// [`euler_each`] on these kernels.
    pub fn euler_each<T: RealField + Copy, O: EulerOutput<T>>(
        &self,
        conv: Convention,
        rotations: &[[T; 9]],
        tol: &Tolerances<T>,
        out: &mut [O],
        kinds: &mut [Kind],
    ) -> Result<()> {
        check_len("out", rotations.len(), out.len())?;
        check_len("kinds", rotations.len(), kinds.len())?;
        self.euler(conv, rotations, &tol.validate()?, out, kinds);
        Ok(())
    }

    /// [`euler_quaternions_each`] on these kernels.
    pub fn euler_quaternions_each<T: RealField + Copy, O: EulerOutput<T>>(
        &self,
        conv: Convention,
        quaternions: &[[T; 4]],
        scalar_first: bool,
        tol: &Tolerances<T>,
        out: &mut [O],
        kinds: &mut [Kind],
    ) -> Result<()> {
        check_len("out", quaternions.len(), out.len())?;
        check_len("kinds", quaternions.len(), kinds.len())?;
        let tol = tol.validate()?;
        self.euler_quaternions(conv, quaternions, scalar_first, &tol, out, kinds);
        Ok(())
    }

    /// [`davenport_each`] on these kernels.
    pub fn davenport_each<T: RealField + Copy>(
        &self,
        solver: &DavenportSolver<T>,
        rotations: &[[T; 9]],
        out: &mut [[[T; 3]; 2]],
        kinds: &mut [Kind],
        residuals: &mut [T],
    ) -> Result<()> {
        check_davenport_lens(rotations.len(), out, kinds, residuals)?;
        self.davenport(solver, rotations, out, kinds, residuals);
        Ok(())
    }
}

/// Row-major rotation matrices of Euler angles (see [`Convention::compose`]).
pub fn compose_euler<T: RealField + Copy>(
    conv: Convention,
    angles: &[[T; 3]],
    out: &mut [[T; 9]],
) -> BatchResult {
    lengths(&[("out", out.len())], angles.len())?;
    for (i, a) in angles.iter().enumerate() {
        crate::rotation::check_finite(a, "angles").map_err(|e| (i, e))?;
        let r = conv.compose(*a);
        out[i] = core::array::from_fn(|k| r[(k / 3, k % 3)]);
    }
    Ok(())
}

/// Generalized Euler angles of row-major rotation matrices (see [`DavenportSolver::decompose`]).
/// Stops at the first item that is not a rotation; [`davenport_each`] answers the others too.
pub fn davenport<T: RealField + Copy>(
    solver: &DavenportSolver<T>,
    rotations: &[[T; 9]],
    out: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
    residuals: &mut [T],
) -> BatchResult {
    davenport_each(solver, rotations, out, kinds, residuals).map_err(|e| (0, e))?;
    first_invalid(kinds, |i| {
        solver.decompose_matrix(&matrix3(&rotations[i])).err()
    })
}

fn dual_parts<T: RealField + Copy>(g: &GeneralizedDual<T>) -> ([[Screw<T>; 3]; 2], Kind, T) {
    crate::outcome::Outcome::stored(g)
}

/// The loop shared by the screw-valued batch entry points: `solve` each row-major 4x4 input and
/// store both solutions' angles and slides, the kind and the residual.
fn dual_batch<T: RealField + Copy>(
    inputs: &[[T; 16]],
    angles: &mut [[[T; 3]; 2]],
    slides: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
    residuals: &mut [T],
    solve: impl Fn(&Matrix4<T>) -> Result<GeneralizedDual<T>>,
) -> BatchResult {
    lengths(
        &[
            ("angles", angles.len()),
            ("slides", slides.len()),
            ("kinds", kinds.len()),
            ("residuals", residuals.len()),
        ],
        inputs.len(),
    )?;
    for (i, m) in inputs.iter().enumerate() {
        let g = solve(&matrix4(m)).map_err(|e| (i, e))?;
        let (sets, kind, res) = dual_parts(&g);
        angles[i] = sets.map(|s| s.map(|x| x.angle));
        slides[i] = sets.map(|s| s.map(|x| x.slide));
        (kinds[i], residuals[i]) = (kind, res);
    }
    Ok(())
}

/// Generalized dual Euler angles of row-major 4x4 rigid motions (see
/// [`GeneralizedDualSolver::decompose`]): angles and slides of both solutions.
pub fn screw<T: RealField + Copy>(
    solver: &GeneralizedDualSolver<T>,
    transforms: &[[T; 16]],
    angles: &mut [[[T; 3]; 2]],
    slides: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
    residuals: &mut [T],
) -> BatchResult {
    dual_batch(transforms, angles, slides, kinds, residuals, |m| {
        solver.decompose_matrix(m)
    })
}

/// 3C inverse kinematics of row-major 4x4 poses (see [`ThreeC::inverse`]): the kind is the
/// outcome's, and each solution within the joint limits is written as it leaves the library
/// ([`crate::three_c::Inverse::outcome_in_range`]: angles in the user's joint range, a family's
/// member within the limits); a solution outside them is written as computed.
pub fn three_c_inverse<T: RealField + Copy>(
    robot: &ThreeC<T>,
    poses: &[[T; 16]],
    angles: &mut [[[T; 3]; 2]],
    slides: &mut [[[T; 3]; 2]],
    kinds: &mut [Kind],
    residuals: &mut [T],
) -> BatchResult {
    dual_batch(poses, angles, slides, kinds, residuals, |m| {
        robot.inverse_matrix(m).map(|ik| ik.outcome_in_range())
    })
}

/// 3C forward kinematics: row-major 4x4 poses (see [`ThreeC::forward`]).
pub fn three_c_forward<T: RealField + Copy>(
    robot: &ThreeC<T>,
    angles: &[[T; 3]],
    slides: &[[T; 3]],
    out: &mut [[T; 16]],
) -> BatchResult {
    lengths(
        &[("slides", slides.len()), ("out", out.len())],
        angles.len(),
    )?;
    for i in 0..angles.len() {
        crate::rotation::check_finite(&angles[i], "joint angles").map_err(|e| (i, e))?;
        crate::rotation::check_finite(&slides[i], "joint slides").map_err(|e| (i, e))?;
        let h = robot
            .forward(&Joints {
                angles: angles[i],
                slides: slides[i],
            })
            .to_homogeneous();
        out[i] = core::array::from_fn(|k| h[(k / 4, k % 4)]);
    }
    Ok(())
}

/// Multi-threaded versions of the batch entry points (feature `rayon`): the input is cut into
/// chunks of [`par::CHUNK`] items, each solved by the sequential function on rayon's pool. On
/// failure the error of the failing item with the smallest index is returned.
#[cfg(feature = "rayon")]
pub mod par {
    use super::*;
    use rayon::prelude::*;

    /// Items per task.
    pub const CHUNK: usize = 4096;

    fn first(results: impl ParallelIterator<Item = BatchResult>) -> BatchResult {
        match results.filter_map(|r| r.err()).min_by_key(|(i, _)| *i) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    fn offset(chunk: usize, r: BatchResult) -> BatchResult {
        r.map_err(|(i, e)| (chunk * CHUNK + i, e))
    }

    /// [`super::euler`] on all cores (both sets or the primary alone, [`EulerOutput`]).
    pub fn euler<T: RealField + Copy, O: EulerOutput<T> + Send>(
        conv: Convention,
        rotations: &[[T; 9]],
        tol: &Tolerances<T>,
        out: &mut [O],
        kinds: &mut [Kind],
    ) -> BatchResult {
        lengths(
            &[("out", out.len()), ("kinds", kinds.len())],
            rotations.len(),
        )?;
        first(
            rotations
                .par_chunks(CHUNK)
                .zip(out.par_chunks_mut(CHUNK))
                .zip(kinds.par_chunks_mut(CHUNK))
                .enumerate()
                .map(|(c, ((r, o), k))| offset(c, super::euler(conv, r, tol, o, k))),
        )
    }

    /// [`super::davenport`] on all cores.
    pub fn davenport<T: RealField + Copy>(
        solver: &DavenportSolver<T>,
        rotations: &[[T; 9]],
        out: &mut [[[T; 3]; 2]],
        kinds: &mut [Kind],
        residuals: &mut [T],
    ) -> BatchResult {
        let n = rotations.len();
        lengths(
            &[
                ("out", out.len()),
                ("kinds", kinds.len()),
                ("residuals", residuals.len()),
            ],
            n,
        )?;
        first(
            rotations
                .par_chunks(CHUNK)
                .zip(out.par_chunks_mut(CHUNK))
                .zip(kinds.par_chunks_mut(CHUNK))
                .zip(residuals.par_chunks_mut(CHUNK))
                .enumerate()
                .map(|(c, (((r, o), k), res))| offset(c, super::davenport(solver, r, o, k, res))),
        )
    }

    /// [`super::screw`] on all cores.
    pub fn screw<T: RealField + Copy>(
        solver: &GeneralizedDualSolver<T>,
        transforms: &[[T; 16]],
        angles: &mut [[[T; 3]; 2]],
        slides: &mut [[[T; 3]; 2]],
        kinds: &mut [Kind],
        residuals: &mut [T],
    ) -> BatchResult {
        lengths(
            &[
                ("angles", angles.len()),
                ("slides", slides.len()),
                ("kinds", kinds.len()),
                ("residuals", residuals.len()),
            ],
            transforms.len(),
        )?;
        first(
            transforms
                .par_chunks(CHUNK)
                .zip(angles.par_chunks_mut(CHUNK))
                .zip(slides.par_chunks_mut(CHUNK))
                .zip(kinds.par_chunks_mut(CHUNK))
                .zip(residuals.par_chunks_mut(CHUNK))
                .enumerate()
                .map(|(c, ((((t, a), s), k), res))| {
                    offset(c, super::screw(solver, t, a, s, k, res))
                }),
        )
    }
}
