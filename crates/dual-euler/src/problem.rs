//! The registry of problems: every decomposition the library offers, as one entry that is
//! built from its description (data: JSON, TOML, a Python dict), decomposes an input,
//! composes a solution back, follows a trajectory and is read through one record layout.
//!
//! A problem is a type implementing [`Problem`]; the registry ([`Description`], [`Solver`],
//! [`Answer`]) is generated from one list, `registry!` below, so adding a decomposition is its
//! module (the solver, its [`Outcome`] and its [`Problem`] impl) plus one line of that list.
//! The CLI's requests and the Python package's generic entry point are built from the
//! registry: neither matches on the problems.
//!
//! ```
//! use dual_euler::problem::{Description, Input};
//! use dual_euler::outcome::Outcome;
//! use dual_euler::{Kind, Tolerances};
//! // SciPy's "ZXZ", as data.
//! let d = Description::Euler(dual_euler::problem::EulerDescription {
//!     convention: dual_euler::Convention::parse("ZXZ")?,
//! });
//! let solver = d.build::<f64>(&Tolerances::default())?;
//! let r = solver.compose(&dual_euler::problem::angles_set([0.1, 0.2, 0.3]));
//! let answer = solver.decompose(&r)?;
//! assert_eq!(answer.kind(), Kind::Regular);
//! let [first, _] = answer.slots();
//! assert!((first[1].angle - 0.2).abs() < 1e-15);
//! assert_eq!(d.name(), "euler");
//! # Ok::<(), dual_euler::Error>(())
//! ```
//!
//! Angles are radians everywhere in the registry (a robot description's own `degrees` unit is
//! the robot's, [`crate::three_c::RobotDescription`]).

use crate::continuity;
use crate::davenport::{Davenport, DavenportSolver};
use crate::euler::{Convention, EulerAngles};
use crate::generalized_dual::{GeneralizedDual, GeneralizedDualSolver};
use crate::jacobian::{Jacobian, Perturbation, motion_jacobian, rotation_jacobian};
use crate::kappa::{KappaDescription, KappaGoniometer};
use crate::outcome::{Combination, Frame, Kind, Outcome};
use crate::screw::{DualZxz, Line, Screw};
use crate::three_c::{Inverse, Joints, RobotDescription, ThreeC};
use crate::tolerance::Tolerances;
use crate::{Error, Result};
use nalgebra::{Isometry3, RealField, Rotation3, Unit, Vector3};

/// One solution of any problem: three angles and three slides (zero for a rotation).
pub type Set<T> = [Screw<T>; 3];

/// A rotation's angles as a [`Set`] (slides zero).
pub fn angles_set<T: RealField + Copy>(a: [T; 3]) -> Set<T> {
    a.map(|x| Screw::new(x, T::zero()))
}

/// What a problem decomposes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum InputKind {
    /// A rotation (matrix or unit quaternion).
    Rotation,
    /// A rigid motion (4x4 homogeneous matrix).
    Motion,
}

impl InputKind {
    /// Its name in messages: `"a rotation"` or `"a rigid motion"`.
    pub const fn name(self) -> &'static str {
        match self {
            InputKind::Rotation => "a rotation",
            InputKind::Motion => "a rigid motion",
        }
    }
}

/// An input of any problem, checked (a rotation, a rigid motion).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Input<T: RealField + Copy> {
    /// A rotation.
    Rotation(Rotation3<T>),
    /// A rigid motion.
    Motion(Isometry3<T>),
}

impl<T: RealField + Copy> Input<T> {
    /// Its kind.
    pub fn kind(&self) -> InputKind {
        match self {
            Input::Rotation(_) => InputKind::Rotation,
            Input::Motion(_) => InputKind::Motion,
        }
    }

    /// The rotation, or [`Error::WrongInput`] for `problem`.
    pub fn rotation(&self, problem: &'static str) -> Result<Rotation3<T>> {
        match self {
            Input::Rotation(r) => Ok(*r),
            Input::Motion(_) => Err(wrong(problem, InputKind::Rotation, self.kind())),
        }
    }

    /// The rigid motion, or [`Error::WrongInput`] for `problem`.
    pub fn motion(&self, problem: &'static str) -> Result<Isometry3<T>> {
        match self {
            Input::Motion(m) => Ok(*m),
            Input::Rotation(_) => Err(wrong(problem, InputKind::Motion, self.kind())),
        }
    }
}

fn wrong(problem: &'static str, expected: InputKind, got: InputKind) -> Error {
    Error::WrongInput {
        problem,
        expected: expected.name(),
        got: got.name(),
    }
}

/// The solution type of an answer read as a [`Set`]: angles (slides zero) or screws.
pub trait AsSet<T> {
    /// As three screws.
    fn as_set(&self) -> Set<T>;
}

impl<T: RealField + Copy> AsSet<T> for [T; 3] {
    fn as_set(&self) -> Set<T> {
        angles_set(*self)
    }
}

impl<T: Copy> AsSet<T> for [Screw<T>; 3] {
    fn as_set(&self) -> Set<T> {
        *self
    }
}

/// One decomposition: built from its description, it decomposes an input into an
/// [`Outcome`], composes a solution back, and follows a trajectory. Every entry of the
/// registry implements it; the registry's [`Solver`] dispatches to it.
pub trait Problem<T: RealField + Copy>: Sized {
    /// Its name: the batch protocol's `op`, the CLI subcommand, the Python function's stem.
    const NAME: &'static str;
    /// What it decomposes.
    const INPUT: InputKind;
    /// Its description as data.
    type Description;
    /// Its answer.
    type Answer: Outcome<Scalar = T, Set: AsSet<T>>;
    /// Builds it from its description with tolerances `tol`.
    fn build(d: &Self::Description, tol: &Tolerances<T>) -> Result<Self>;
    /// Decomposes a checked input (of kind [`Problem::INPUT`]; another is
    /// [`Error::WrongInput`]).
    fn decompose(&self, input: &Input<T>) -> Result<Self::Answer>;
    /// What a solution composes to.
    fn compose(&self, set: &Set<T>) -> Input<T>;
    /// The solution of a trajectory's first frame (`None`: none is admitted, a robot's limits).
    fn first(&self, answer: &Self::Answer) -> Option<Set<T>> {
        Some(continuity::first(answer).as_set())
    }
    /// The solution of `answer` (the decomposition of `input`) nearest the previous frame's.
    fn follow(&self, input: &Input<T>, previous: &Set<T>, answer: &Self::Answer) -> Option<Set<T>>;
    /// The Jacobian of the solution `set` of `input` with respect to a perturbation of the
    /// input ([`crate::jacobian`]): 3x3 for a rotation, 6x6 for a rigid motion.
    fn jacobian(&self, input: &Input<T>, set: &Set<T>, perturbation: Perturbation) -> Jacobian<T>;
}

/// [`rotation_jacobian`] of angles about `axes` in `frame` at the rotation `input`.
fn angles_jacobian<T: RealField + Copy>(
    axes: &[Unit<Vector3<T>>; 3],
    frame: Frame,
    input: &Input<T>,
    set: &Set<T>,
    perturbation: Perturbation,
    rank: T,
) -> Jacobian<T> {
    let w = crate::rates::axes_at(axes, frame, angles_of(set));
    let r = match input {
        Input::Rotation(r) => *r,
        Input::Motion(m) => m.rotation.to_rotation_matrix(),
    };
    rotation_jacobian(&w, &r, perturbation, rank)
}

/// [`motion_jacobian`] of screws about `lines` (their zero configuration) at `input`.
fn screws_jacobian<T: RealField + Copy>(
    lines: &[Line<T>; 3],
    input: &Input<T>,
    set: &Set<T>,
    perturbation: Perturbation,
    rank: T,
) -> Jacobian<T> {
    let j = crate::least_squares::joint_lines(lines, set);
    motion_jacobian(&j.w, &j.q, &pose_of(input), perturbation, rank)
}

fn pose_of<T: RealField + Copy>(input: &Input<T>) -> Isometry3<T> {
    match input {
        Input::Motion(m) => *m,
        Input::Rotation(r) => Isometry3::from_parts(
            nalgebra::Translation3::identity(),
            nalgebra::UnitQuaternion::from_rotation_matrix(r),
        ),
    }
}

fn angles_of<T: Copy>(s: &Set<T>) -> [T; 3] {
    s.map(|x| x.angle)
}

fn to_vector<T: RealField + Copy>(v: &[f64; 3]) -> Vector3<T> {
    Vector3::from_fn(|i, _| nalgebra::convert(v[i]))
}

// ---------------------------------------------------------------------------------------------
// The entries

/// Standard Euler angles in one of the 24 conventions ([`Convention`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct EulerDescription {
    /// SciPy's name: `"ZXZ"` intrinsic, `"zxz"` extrinsic (read as [`Convention::parse`]
    /// reads it, refused with its message).
    pub convention: Convention,
}

/// Standard Euler angles with their tolerances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Euler<T: RealField + Copy> {
    /// The convention.
    pub convention: Convention,
    /// The tolerances (`gimbal_lock`).
    pub tolerances: Tolerances<T>,
}

impl<T: RealField + Copy> Problem<T> for Euler<T> {
    const NAME: &'static str = "euler";
    const INPUT: InputKind = InputKind::Rotation;
    type Description = EulerDescription;
    type Answer = EulerAngles<T>;
    fn build(d: &EulerDescription, tol: &Tolerances<T>) -> Result<Self> {
        Ok(Self {
            convention: d.convention,
            tolerances: tol.validate()?,
        })
    }
    fn decompose(&self, input: &Input<T>) -> Result<EulerAngles<T>> {
        let r = input.rotation(Self::NAME)?;
        Ok(self.convention.decompose_with(&r, &self.tolerances))
    }
    fn compose(&self, set: &Set<T>) -> Input<T> {
        Input::Rotation(self.convention.compose(angles_of(set)))
    }
    fn follow(&self, _: &Input<T>, previous: &Set<T>, answer: &EulerAngles<T>) -> Option<Set<T>> {
        Some(angles_set(continuity::follow_euler(
            angles_of(previous),
            answer,
        )))
    }
    fn jacobian(&self, input: &Input<T>, set: &Set<T>, p: Perturbation) -> Jacobian<T> {
        let axes = self.convention.axes().map(|a| {
            let mut v = Vector3::zeros();
            v[a.index()] = T::one();
            Unit::new_unchecked(v)
        });
        let frame = self.convention.frame();
        angles_jacobian(&axes, frame, input, set, p, self.tolerances.rank)
    }
}

/// Davenport angles about three axes ([`DavenportSolver`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct DavenportDescription {
    /// The three axes (any non-zero length).
    pub axes: [[f64; 3]; 3],
    /// `R = R_n3(a3) R_n2(a2) R_n1(a1)` instead of `R_n1(a1) R_n2(a2) R_n3(a3)`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub extrinsic: bool,
}

impl<T: RealField + Copy> Problem<T> for DavenportSolver<T> {
    const NAME: &'static str = "davenport";
    const INPUT: InputKind = InputKind::Rotation;
    type Description = DavenportDescription;
    type Answer = Davenport<T>;
    fn build(d: &DavenportDescription, tol: &Tolerances<T>) -> Result<Self> {
        let frame = if d.extrinsic {
            Frame::Extrinsic
        } else {
            Frame::Intrinsic
        };
        DavenportSolver::with_tolerances(d.axes.each_ref().map(to_vector), frame, tol)
    }
    fn decompose(&self, input: &Input<T>) -> Result<Davenport<T>> {
        Ok(DavenportSolver::decompose(
            self,
            &input.rotation(Self::NAME)?,
        ))
    }
    fn compose(&self, set: &Set<T>) -> Input<T> {
        Input::Rotation(DavenportSolver::compose(self, angles_of(set)))
    }
    fn follow(&self, _: &Input<T>, previous: &Set<T>, answer: &Davenport<T>) -> Option<Set<T>> {
        Some(angles_set(continuity::follow_davenport(
            angles_of(previous),
            answer,
        )))
    }
    fn jacobian(&self, input: &Input<T>, set: &Set<T>, p: Perturbation) -> Jacobian<T> {
        let rank = self.tolerances().rank;
        angles_jacobian(&self.axes(), self.frame(), input, set, p, rank)
    }
}

/// Dual ZXZ Euler angles ([`crate::screw::dual_zxz_with`]): nothing to describe.
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct DualZxzDescription {}

/// Dual ZXZ Euler angles with their tolerances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualZxzProblem<T: RealField + Copy> {
    /// The tolerances (`gimbal_lock`).
    pub tolerances: Tolerances<T>,
}

impl<T: RealField + Copy> Problem<T> for DualZxzProblem<T> {
    const NAME: &'static str = "dual_zxz";
    const INPUT: InputKind = InputKind::Motion;
    type Description = DualZxzDescription;
    type Answer = DualZxz<T>;
    fn build(_: &DualZxzDescription, tol: &Tolerances<T>) -> Result<Self> {
        Ok(Self {
            tolerances: tol.validate()?,
        })
    }
    fn decompose(&self, input: &Input<T>) -> Result<DualZxz<T>> {
        Ok(crate::screw::dual_zxz_with(
            &input.motion(Self::NAME)?,
            &self.tolerances,
        ))
    }
    fn compose(&self, set: &Set<T>) -> Input<T> {
        Input::Motion(crate::screw::compose_dual_zxz(*set))
    }
    fn follow(&self, _: &Input<T>, previous: &Set<T>, answer: &DualZxz<T>) -> Option<Set<T>> {
        Some(continuity::follow_dual_zxz(*previous, answer))
    }
    fn jacobian(&self, input: &Input<T>, set: &Set<T>, p: Perturbation) -> Jacobian<T> {
        let lines = [Line::z_axis(), x_axis_line(), Line::z_axis()];
        screws_jacobian(&lines, input, set, p, self.tolerances.rank)
    }
}

/// The x axis as a line.
fn x_axis_line<T: RealField + Copy>() -> Line<T> {
    Line::new(Vector3::x(), Vector3::zeros()).unwrap_or_else(|_| Line::z_axis())
}

/// A line of a [`ScrewDescription`]: a direction (any non-zero length) and a point.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct LineDescription {
    /// The direction.
    pub direction: [f64; 3],
    /// A point of the line.
    pub point: [f64; 3],
}

/// Screws about three lines ([`GeneralizedDualSolver`]).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ScrewDescription {
    /// The three lines.
    pub lines: [LineDescription; 3],
}

impl<T: RealField + Copy> Problem<T> for GeneralizedDualSolver<T> {
    const NAME: &'static str = "screw";
    const INPUT: InputKind = InputKind::Motion;
    type Description = ScrewDescription;
    type Answer = GeneralizedDual<T>;
    fn build(d: &ScrewDescription, tol: &Tolerances<T>) -> Result<Self> {
        let mut lines = [Line::z_axis(); 3];
        for (l, given) in lines.iter_mut().zip(&d.lines) {
            *l = Line::new(to_vector(&given.direction), to_vector(&given.point))?;
        }
        GeneralizedDualSolver::with_tolerances(lines, tol)
    }
    fn decompose(&self, input: &Input<T>) -> Result<GeneralizedDual<T>> {
        Ok(GeneralizedDualSolver::decompose(
            self,
            &input.motion(Self::NAME)?,
        ))
    }
    fn compose(&self, set: &Set<T>) -> Input<T> {
        Input::Motion(GeneralizedDualSolver::compose(self, *set))
    }
    fn follow(
        &self,
        input: &Input<T>,
        previous: &Set<T>,
        answer: &GeneralizedDual<T>,
    ) -> Option<Set<T>> {
        let t = input.motion(Self::NAME).ok()?;
        Some(continuity::follow_dual(self, &t, *previous, answer))
    }
    fn jacobian(&self, input: &Input<T>, set: &Set<T>, p: Perturbation) -> Jacobian<T> {
        screws_jacobian(&self.lines(), input, set, p, self.tolerances().rank)
    }
}

/// A 3C robot's inverse kinematics ([`ThreeC`]), described by a robot file's contents.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ThreeCDescription {
    /// The robot.
    pub robot: RobotDescription,
}

fn joints<T: Copy>(s: &Set<T>) -> Joints<T> {
    Joints {
        angles: s.map(|x| x.angle),
        slides: s.map(|x| x.slide),
    }
}

fn joint_set<T: Copy>(j: &Joints<T>) -> Set<T> {
    core::array::from_fn(|i| Screw::new(j.angles[i], j.slides[i]))
}

impl<T: RealField + Copy> Problem<T> for ThreeC<T> {
    const NAME: &'static str = "ik3c";
    const INPUT: InputKind = InputKind::Motion;
    type Description = ThreeCDescription;
    type Answer = Inverse<T>;
    fn build(d: &ThreeCDescription, tol: &Tolerances<T>) -> Result<Self> {
        d.robot.build_with(tol)
    }
    fn decompose(&self, input: &Input<T>) -> Result<Inverse<T>> {
        Ok(self.inverse(&input.motion(Self::NAME)?))
    }
    fn compose(&self, set: &Set<T>) -> Input<T> {
        Input::Motion(self.forward(&joints(set)))
    }
    fn first(&self, answer: &Inverse<T>) -> Option<Set<T>> {
        continuity::first_three_c(self, answer).map(|j| joint_set(&j))
    }
    fn follow(&self, _: &Input<T>, previous: &Set<T>, answer: &Inverse<T>) -> Option<Set<T>> {
        continuity::follow_three_c(self, &joints(previous), answer).map(|j| joint_set(&j))
    }
    fn jacobian(&self, input: &Input<T>, set: &Set<T>, p: Perturbation) -> Jacobian<T> {
        // Joint axis i is the z axis of F_(i-1) through its origin (ThreeC::frames); the tool
        // is fixed to F_3, so the end effector's space twist is the chain's.
        let f = self.frames(&joints(set));
        let before = [f.base, f.links[0], f.links[1]];
        let w = before.map(|b| b.rotation * Vector3::z());
        let q = before.map(|b| b.translation.vector);
        motion_jacobian(&w, &q, &pose_of(input), p, self.tolerances().rank)
    }
}

// ---------------------------------------------------------------------------------------------
// The registry

/// Generates the registry's three enums and their dispatch from one list of entries:
/// `Variant => problem type, description type, answer type`.
macro_rules! registry {
    ($($(#[$doc:meta])* $v:ident => $p:ident, $d:ty, $a:ident;)*) => {
        /// A problem's description as data, tagged by its name in the field `problem`
        /// (`{"problem": "euler", "convention": "ZXZ"}`); unknown fields are refused.
        #[derive(Clone, Debug, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[cfg_attr(feature = "serde", serde(tag = "problem", rename_all = "snake_case"))]
        #[allow(clippy::large_enum_variant)] // a robot's description; one per solver built
        pub enum Description {
            $($(#[$doc])* $v($d),)*
        }

        /// A problem, built.
        #[derive(Clone, Debug, PartialEq)]
        #[allow(clippy::large_enum_variant)] // one per decomposition, built once, not stored in bulk
        pub enum Solver<T: RealField + Copy> {
            $($(#[$doc])* $v($p<T>),)*
        }

        /// An answer of any problem.
        #[derive(Clone, Debug, PartialEq)]
        pub enum Answer<T: RealField + Copy> {
            $($(#[$doc])* $v($a<T>),)*
        }

        impl Description {
            /// Every problem's name, in the registry's order.
            pub const NAMES: &'static [&'static str] = &[$(<$p<f64> as Problem<f64>>::NAME),*];

            /// Its problem's name ([`Problem::NAME`]).
            pub fn name(&self) -> &'static str {
                match self { $(Description::$v(_) => <$p<f64> as Problem<f64>>::NAME,)* }
            }

            /// What it decomposes.
            pub fn input(&self) -> InputKind {
                match self { $(Description::$v(_) => <$p<f64> as Problem<f64>>::INPUT,)* }
            }

            /// Builds the problem in `T` with tolerances `tol`.
            pub fn build<T: RealField + Copy>(&self, tol: &Tolerances<T>) -> Result<Solver<T>> {
                Ok(match self { $(Description::$v(d) => Solver::$v(<$p<T>>::build(d, tol)?),)* })
            }
        }

        impl<T: RealField + Copy> Solver<T> {
            /// Its problem's name.
            pub fn name(&self) -> &'static str {
                match self { $(Solver::$v(_) => <$p<T> as Problem<T>>::NAME,)* }
            }

            /// What it decomposes.
            pub fn input(&self) -> InputKind {
                match self { $(Solver::$v(_) => <$p<T> as Problem<T>>::INPUT,)* }
            }

            /// Decomposes a checked input ([`Error::WrongInput`] for the other kind).
            pub fn decompose(&self, input: &Input<T>) -> Result<Answer<T>> {
                Ok(match self { $(Solver::$v(p) => Answer::$v(Problem::decompose(p, input)?),)* })
            }

            /// What a solution composes to.
            pub fn compose(&self, set: &Set<T>) -> Input<T> {
                match self { $(Solver::$v(p) => Problem::compose(p, set),)* }
            }

            /// A trajectory's first frame ([`Problem::first`]).
            pub fn first(&self, answer: &Answer<T>) -> Option<Set<T>> {
                match (self, answer) {
                    $((Solver::$v(p), Answer::$v(a)) => Problem::first(p, a),)*
                    _ => None,
                }
            }

            /// The Jacobian of the solution `set` of `input` ([`Problem::jacobian`]).
            pub fn jacobian(&self, input: &Input<T>, set: &Set<T>, perturbation: Perturbation)
                -> Jacobian<T> {
                match self { $(Solver::$v(p) => Problem::jacobian(p, input, set, perturbation),)* }
            }

            /// The next frame of a trajectory ([`Problem::follow`]); `None` also when `answer`
            /// is another problem's.
            pub fn follow(&self, input: &Input<T>, previous: &Set<T>, answer: &Answer<T>)
                -> Option<Set<T>> {
                match (self, answer) {
                    $((Solver::$v(p), Answer::$v(a)) => Problem::follow(p, input, previous, a),)*
                    _ => None,
                }
            }
        }

        /// Every answer read as its problem's [`Outcome`], solutions as [`Set`]s.
        impl<T: RealField + Copy> Outcome for Answer<T> {
            type Scalar = T;
            type Set = Set<T>;
            fn kind(&self) -> Kind {
                match self { $(Answer::$v(a) => a.kind(),)* }
            }
            fn slots(&self) -> [Set<T>; 2] {
                match self { $(Answer::$v(a) => a.slots().map(|s| s.as_set()),)* }
            }
            fn exact_count(&self) -> usize {
                match self { $(Answer::$v(a) => a.exact_count(),)* }
            }
            fn residual(&self) -> Option<T> {
                match self { $(Answer::$v(a) => a.residual(),)* }
            }
            fn lock(&self) -> Option<(Combination, T)> {
                match self { $(Answer::$v(a) => a.lock(),)* }
            }
            fn free_slides(&self) -> Option<[T; 3]> {
                match self { $(Answer::$v(a) => a.free_slides(),)* }
            }
            fn other(&self) -> Option<(Set<T>, T)> {
                match self { $(Answer::$v(a) => a.other().map(|(s, r)| (s.as_set(), r)),)* }
            }
            fn angle_free(&self) -> bool {
                match self { $(Answer::$v(a) => a.angle_free(),)* }
            }
        }
    };
}

registry! {
    /// Standard Euler angles.
    Euler => Euler, EulerDescription, EulerAngles;
    /// Davenport angles about three axes.
    Davenport => DavenportSolver, DavenportDescription, Davenport;
    /// Dual ZXZ Euler angles.
    DualZxz => DualZxzProblem, DualZxzDescription, DualZxz;
    /// Screws about three lines.
    Screw => GeneralizedDualSolver, ScrewDescription, GeneralizedDual;
    /// A 3C robot's inverse kinematics.
    Ik3c => ThreeC, ThreeCDescription, Inverse;
    /// Kappa goniometer settings.
    Kappa => KappaGoniometer, KappaDescription, Davenport;
}

impl<T: RealField + Copy> Answer<T> {
    /// The 3C answer, with its joint-limit checks (the other problems have none).
    pub fn three_c(&self) -> Option<&Inverse<T>> {
        match self {
            Answer::Ik3c(ik) => Some(ik),
            _ => None,
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The record

/// One field of [`RECORD`]: its name, its width, whether its values are angles (converted by
/// a surface that answers in degrees).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Field {
    /// The name.
    pub name: &'static str,
    /// How many numbers.
    pub width: usize,
    /// Whether they are angles.
    pub angle: bool,
}

const fn field(name: &'static str, width: usize, angle: bool) -> Field {
    Field { name, width, angle }
}

/// The flat record of any answer ([`record`]), field by field: the batch outputs of the
/// registry's bulk path and the Python package's generic records read it by name.
///
/// | field | width | holds |
/// |---|---|---|
/// | `angles` | 6 | the two slots' angles ([`Outcome::slots`]) |
/// | `slides` | 6 | the two slots' slides (zero for a rotation) |
/// | `residual` | 1 | [`Outcome::residual`], 0 when none |
/// | `lock_combination` | 1 | `+1` sum, `-1` difference, 0 no lock |
/// | `lock_value` | 1 | the lock's value, NaN when no lock |
/// | `free_slides` | 3 | [`Outcome::free_slides`], NaN when none |
/// | `other_angles`, `other_slides` | 3, 3 | a `single` answer's other root, NaN otherwise |
/// | `other_residual` | 1 | its residual, NaN otherwise |
/// | `angle_free` | 1 | 1 when a screw lock's angles are free too, else 0 |
/// | `exact_count` | 1 | [`Outcome::exact_count`] |
pub const RECORD: &[Field] = &[
    field("angles", 6, true),
    field("slides", 6, false),
    field("residual", 1, false),
    field("lock_combination", 1, false),
    field("lock_value", 1, true),
    field("free_slides", 3, false),
    field("other_angles", 3, true),
    field("other_slides", 3, false),
    field("other_residual", 1, false),
    field("angle_free", 1, false),
    field("exact_count", 1, false),
];

/// The width of [`RECORD`].
pub const RECORD_WIDTH: usize = {
    let mut w = 0;
    let mut i = 0;
    while i < RECORD.len() {
        w += RECORD[i].width;
        i += 1;
    }
    w
};

/// Writes a record field by field in [`RECORD`]'s order, so that no position is written twice
/// in the code: the layout's table is the one place they come from.
struct Fields<'a, T> {
    out: &'a mut [T; RECORD_WIDTH],
    at: usize,
    field: usize,
}

impl<T: Copy> Fields<'_, T> {
    fn put(&mut self, name: &str, values: &[T]) {
        let f = RECORD[self.field];
        debug_assert!(
            f.name == name && f.width == values.len(),
            "{name} out of order"
        );
        self.out[self.at..self.at + values.len()].copy_from_slice(values);
        self.at += f.width;
        self.field += 1;
    }
}

/// The record of an answer ([`RECORD`]'s layout).
pub fn record<O: Outcome<Set = Set<T>, Scalar = T>, T: RealField + Copy>(
    answer: &O,
) -> [T; RECORD_WIDTH] {
    let nan = T::zero() / T::zero();
    let flag = |b: bool| if b { T::one() } else { T::zero() };
    let mut out = [nan; RECORD_WIDTH];
    let mut w = Fields {
        out: &mut out,
        at: 0,
        field: 0,
    };
    let slots = answer.slots();
    let part =
        |f: fn(&Screw<T>) -> T| -> [T; 6] { core::array::from_fn(|i| f(&slots[i / 3][i % 3])) };
    w.put("angles", &part(|s| s.angle));
    w.put("slides", &part(|s| s.slide));
    w.put("residual", &[answer.residual().unwrap_or_else(T::zero)]);
    let (c, v) = answer
        .lock()
        .map_or((T::zero(), nan), |(c, v)| (c.sign(), v));
    w.put("lock_combination", &[c]);
    w.put("lock_value", &[v]);
    w.put("free_slides", &answer.free_slides().unwrap_or([nan; 3]));
    let (o, r) = answer
        .other()
        .map_or(([Screw::new(nan, nan); 3], nan), |(o, r)| (o, r));
    w.put("other_angles", &o.map(|s| s.angle));
    w.put("other_slides", &o.map(|s| s.slide));
    w.put("other_residual", &[r]);
    w.put("angle_free", &[flag(answer.angle_free())]);
    w.put(
        "exact_count",
        &[nalgebra::convert(answer.exact_count() as f64)],
    );
    out
}

/// The record of an item that failed its check: NaN, no lock, no exact solution.
pub fn invalid_record<T: RealField + Copy>() -> [T; RECORD_WIDTH] {
    let nan = T::zero() / T::zero();
    let mut out = [nan; RECORD_WIDTH];
    let mut w = Fields {
        out: &mut out,
        at: 0,
        field: 0,
    };
    for f in RECORD {
        // No lock, no free angles, no exact solution; NaN for everything else.
        let value = match f.name {
            "lock_combination" | "angle_free" | "exact_count" => T::zero(),
            _ => nan,
        };
        w.put(f.name, &[value; 6][..f.width]);
    }
    out
}

/// Decomposes `n` inputs read by `input(i)` (a failed check is `Err`), writing each answer's
/// [`record`] into `records` (`RECORD_WIDTH` per item) and its kind into `kinds`
/// ([`Kind::Invalid`] for a failed check, whose error is returned by `errors` order: the first
/// one). The registry's bulk path for every problem; the rotation problems also have vector
/// kernels ([`crate::batch`]).
pub fn decompose_each<T: RealField + Copy>(
    solver: &Solver<T>,
    n: usize,
    input: impl Fn(usize) -> Result<Input<T>>,
    records: &mut [T],
    kinds: &mut [Kind],
) -> Result<Option<(usize, Error)>> {
    if records.len() != n * RECORD_WIDTH {
        return Err(Error::LengthMismatch {
            what: "records",
            expected: n * RECORD_WIDTH,
            got: records.len(),
        });
    }
    if kinds.len() != n {
        return Err(Error::LengthMismatch {
            what: "kinds",
            expected: n,
            got: kinds.len(),
        });
    }
    let mut first_error = None;
    for (i, (rec, kind)) in records
        .chunks_exact_mut(RECORD_WIDTH)
        .zip(kinds.iter_mut())
        .enumerate()
    {
        match input(i).and_then(|x| solver.decompose(&x)) {
            Ok(a) => {
                rec.copy_from_slice(&record(&a));
                *kind = a.kind();
            }
            Err(e) => {
                rec.copy_from_slice(&invalid_record());
                *kind = Kind::Invalid;
                if first_error.is_none() {
                    first_error = Some((i, e));
                }
            }
        }
    }
    Ok(first_error)
}
