//! The 3C manipulator: three cylindrical joints (paper, Section 4; Pennock and Vierstra 1990,
//! "The inverse kinematics of a three-cylindric robot", Int. J. Robotics Research 9(4)).
//!
//! # The chain
//! Standard Denavit-Hartenberg links `(alpha_i, a_i)` and joint variables `(theta_i, d_i)`:
//!
//! ```text
//! E = base * prod_i [ R_z(theta_i) T_z(d_i) R_x(alpha_i) T_x(a_i) ] * tool
//! ```
//!
//! with `theta_i = q_i + offset_i` and `d_i = s_i + slide_offset_i` for the user's joint values
//! `q_i`, `s_i` ([`Joints`]).
//!
//! # Inverse kinematics (paper, Section 4)
//! Write `Z_i = R_z(theta_i) T_z(d_i)` and `X_i = R_x(alpha_i) T_x(a_i)`. Then
//! `Z_1 X_1 Z_2 X_2 Z_3 = base^-1 E tool^-1 X_3^-1 = F`, and since
//! `Z_1 X_1 Z_2 X_2 Z_3 = S_L1(theta_1, d_1) S_L2(theta_2, d_2) S_L3(theta_3, d_3) X_1 X_2` with
//! the joint lines at the zero configuration `L1 = z`, `L2 = X_1(z)`, `L3 = X_1 X_2(z)`, the
//! joint variables are the generalized dual Euler angles of `F (X_1 X_2)^-1` about those lines
//! ([`crate::generalized_dual`]). Its loop, `X(-gamma) Z(theta_1 - beta) X(alpha_1) Z(theta_2)
//! X(alpha_2) Z(theta_3 - delta) = I` with `F = Z(beta) X(gamma) Z(delta)`, is the paper's
//! equation (10): the revolute angles come from Section 2, the slides from equation (6). Every
//! solution is returned (two in general); the degenerate cases are those of
//! [`GeneralizedDual`].
//!
//! Adjacent joint axes must not be parallel (`alpha_1`, `alpha_2` away from `0` and `pi`);
//! such robots are refused with [`Error::ParallelAxes`].
//!
//! # Example: the paper's robot
//! ```
//! use dual_euler::three_c::{Joints, Link, ThreeC};
//! use nalgebra::{Isometry3, Matrix4, Vector3};
//! let d = f64::to_radians;
//! let links = [Link::new(d(-30.0), 35.0), Link::new(d(70.0), 0.0), Link::new(0.0, 30.0)];
//! let tool = Isometry3::translation(0.0, 0.0, 50.0);
//! let robot = ThreeC::new(links)?.with_tool(tool)?;
//! #[rustfmt::skip]
//! let e = Matrix4::new(0.0, 0.0, -1.0, -115.0,
//!                      0.0, 1.0,  0.0,   25.0,
//!                      1.0, 0.0,  0.0,   85.0,
//!                      0.0, 0.0,  0.0,    1.0);
//! let ik = robot.inverse_matrix(&e)?;
//! let mut found = ik.accepted().map(|j| j.angles[0].to_degrees()).collect::<Vec<_>>();
//! found.sort_by(f64::total_cmp);
//! assert!((found[0] - 43.16).abs() < 0.01 && (found[1] - 136.84).abs() < 0.01);
//! for joints in ik.accepted() {
//!     let pose = robot.forward(joints).to_homogeneous();
//!     assert!((pose - e).abs().max() < 1e-12);
//! }
//! # Ok::<(), dual_euler::Error>(())
//! ```

use crate::error::{Error, Result};
use crate::euler::wrap;
use crate::generalized_dual::{GeneralizedDual, GeneralizedDualSolver, Judge, Trig};
use crate::screw::{Line, Screw, check_motion, check_rigid};
use crate::to_f64;
use crate::tolerance::Tolerances;

mod description;
mod limits;
pub use description::RobotDescription;
use nalgebra::{
    Isometry3, Matrix3, Matrix4, RealField, Rotation3, Translation3, UnitQuaternion, Vector3,
};

/// The frames along a 3C chain at one configuration ([`ThreeC::frames`]), all in the frame of
/// the base's parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frames<T: RealField> {
    /// `F_0`, the base: joint axis 1 is its `z` axis.
    pub base: Isometry3<T>,
    /// `J_i = F_(i-1) R_z(theta_i) T_z(d_i)`: on joint axis `i`, after the joint's motion.
    pub joints: [Isometry3<T>; 3],
    /// `F_i = J_i R_x(alpha_i) T_x(a_i)`: the end of link `i`; joint axis `i + 1` is its `z`.
    pub links: [Isometry3<T>; 3],
    /// The end effector, `E = F_3 tool` (the forward kinematics).
    pub tool: Isometry3<T>,
}

/// One Denavit-Hartenberg link: the twist `alpha` about x and the length `a` along x.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Link<T> {
    /// Twist about x (radians, or degrees in a [`RobotDescription`] with `degrees = true`).
    pub alpha: T,
    /// Length along x.
    pub a: T,
}

impl<T> Link<T> {
    /// A link from its twist and length.
    pub const fn new(alpha: T, a: T) -> Self {
        Self { alpha, a }
    }
}

/// Joint values: the revolute angles `theta_i` and the prismatic slides `d_i`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Joints<T> {
    /// `theta_1..3` (radians).
    pub angles: [T; 3],
    /// `d_1..3`.
    pub slides: [T; 3],
}

impl<T: RealField + Copy> Joints<T> {
    /// All zero.
    pub fn zero() -> Self {
        Self {
            angles: [T::zero(); 3],
            slides: [T::zero(); 3],
        }
    }

    fn from_screws(s: &[Screw<T>; 3]) -> Self {
        Self {
            angles: s.map(|x| x.angle),
            slides: s.map(|x| x.slide),
        }
    }
}

/// The range allowed for one joint's angle and slide (`[min, max]`, inclusive); `None` is
/// unlimited. An angle is accepted when some `theta + 2 pi k` lies in its range, and that value
/// is reported.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct JointLimit<T> {
    /// Range of `theta_i`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub angle: Option<[T; 2]>,
    /// Range of `d_i`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub slide: Option<[T; 2]>,
}

impl<T> Default for JointLimit<T> {
    fn default() -> Self {
        Self {
            angle: None,
            slide: None,
        }
    }
}

/// Which joint variable broke its limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Variable {
    /// The revolute angle `theta_i`.
    Angle,
    /// The prismatic slide `d_i`.
    Slide,
}

/// Why a solution was dropped: the first variable outside its range.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LimitViolation {
    /// Joint index, `0` for the first joint.
    pub joint: usize,
    /// Angle or slide.
    pub variable: Variable,
    /// The value (for an angle, the one in `(-pi, pi]`), in the robot's units.
    pub value: f64,
    /// The range it is outside, in the robot's units.
    pub range: [f64; 2],
    /// Whether `value` and `range` are in degrees (an angle of a robot built with
    /// [`ThreeC::with_degrees`]).
    #[cfg_attr(feature = "serde", serde(default))]
    pub degrees: bool,
}

impl core::fmt::Display for LimitViolation {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let name = match self.variable {
            Variable::Angle => "theta",
            Variable::Slide => "d",
        };
        let unit = if self.degrees { " deg" } else { "" };
        write!(
            f,
            "{name}{} = {}{unit} is outside [{}, {}]{unit}",
            self.joint + 1,
            self.value,
            self.range[0],
            self.range[1]
        )
    }
}

/// One exact inverse-kinematics solution, kept or dropped by the joint limits.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Checked<T> {
    /// Within every limit.
    Accepted(Joints<T>),
    /// Outside a limit.
    Dropped {
        /// The solution.
        joints: Joints<T>,
        /// The first limit it breaks.
        violation: LimitViolation,
    },
}

/// The result of [`ThreeC::inverse`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Inverse<T: RealField> {
    /// The decomposition, in joint variables (offsets removed), before limits: its kind says
    /// whether the pose is regular, a double root, a gimbal lock or unreachable.
    pub outcome: GeneralizedDual<T>,
    /// Each exact solution of `outcome`, accepted or dropped with the reason.
    pub checked: [Option<Checked<T>>; 2],
    /// The pose asked for: what every accepted member of a family is judged against, here and
    /// when a trajectory is followed ([`crate::continuity::follow_three_c`]).
    pub pose: Isometry3<T>,
}

impl<T: RealField + Copy> Inverse<T> {
    /// The outcome as it leaves the library: each accepted solution replaced by its checked
    /// values (angles in the user's joint range, a family's member within the limits); dropped
    /// solutions as computed (their reasons are in `checked`).
    pub fn outcome_in_range(&self) -> GeneralizedDual<T> {
        let mut out = self.outcome;
        let fix = |k: usize, set: &mut [Screw<T>; 3]| {
            if let Some(Checked::Accepted(j)) = self.checked[k] {
                *set = core::array::from_fn(|i| Screw::new(j.angles[i], j.slides[i]));
            }
        };
        match &mut out {
            GeneralizedDual::Regular { sets } => {
                let [a, b] = sets;
                fix(0, a);
                fix(1, b);
            }
            GeneralizedDual::Single { set, .. } | GeneralizedDual::DoubleRoot { set, .. } => {
                fix(0, set)
            }
            GeneralizedDual::GimbalLock(lock) => {
                let [a, b] = &mut lock.sets;
                fix(0, a);
                fix(1, b);
            }
            GeneralizedDual::Unreachable { .. } => {}
        }
        out
    }

    /// The kind as it leaves the library: [`crate::Kind::OutsideLimits`] when the outcome has
    /// exact solutions and the joint limits drop every one, else the outcome's kind.
    pub fn kind(&self) -> crate::outcome::Kind {
        use crate::outcome::Kind;
        let kind = self.outcome.kind();
        if kind.is_exact() && self.accepted().next().is_none() {
            Kind::OutsideLimits
        } else {
            kind
        }
    }

    /// The kind of a followed frame ([`crate::continuity::follow_three_c`],
    /// [`crate::continuity::first_three_c`]) that `found` a solution within the limits or not:
    /// the outcome's kind when one was found (a follower can find a family's member within the
    /// limits where the reported solutions are not); [`crate::Kind::OutsideLimits`] when the
    /// pose has exact solutions and none is within the limits; the outcome's kind
    /// (`unreachable`) when it has none. The one rule of the CLI's `series --robot` and
    /// Python's `ThreeC.follow`.
    pub fn followed_kind(&self, found: bool) -> crate::outcome::Kind {
        let kind = self.outcome.kind();
        if !found && kind.is_exact() {
            crate::outcome::Kind::OutsideLimits
        } else {
            kind
        }
    }

    /// The solutions within the limits.
    pub fn accepted(&self) -> impl Iterator<Item = &Joints<T>> {
        self.checked.iter().filter_map(|c| match c {
            Some(Checked::Accepted(j)) => Some(j),
            _ => None,
        })
    }
}

/// The answer as it leaves the library: [`Inverse::kind`] (`outside_limits` when the limits drop
/// every solution) and the solutions of [`Inverse::outcome_in_range`], in joint variables.
impl<T: RealField + Copy> crate::outcome::Outcome for Inverse<T> {
    type Scalar = T;
    type Set = [Screw<T>; 3];
    fn kind(&self) -> crate::outcome::Kind {
        Inverse::kind(self)
    }
    fn slots(&self) -> [[Screw<T>; 3]; 2] {
        self.outcome_in_range().slots()
    }
    fn exact_count(&self) -> usize {
        self.outcome.exact_count()
    }
    fn residual(&self) -> Option<T> {
        self.outcome.residual()
    }
    fn lock(&self) -> Option<(crate::outcome::Combination, T)> {
        self.outcome.lock()
    }
    fn free_slides(&self) -> Option<[T; 3]> {
        self.outcome.free_slides()
    }
    fn other(&self) -> Option<([Screw<T>; 3], T)> {
        self.outcome.other()
    }
    fn angle_free(&self) -> bool {
        self.outcome.angle_free()
    }
}

/// A 3C manipulator; see the module docs for the chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThreeC<T: RealField + Copy> {
    links: [Link<T>; 3],
    base: Isometry3<T>,
    tool: Isometry3<T>,
    offsets: Joints<T>,
    limits: [JointLimit<T>; 3],
    solver: GeneralizedDualSolver<T>,
    /// `(X_1 X_2)^-1` and `X_3^-1`, and the factors of the solver's target
    /// `base^-1 E (tool^-1 X_3^-1 (X_1 X_2)^-1)`, kept up to date by the builders.
    x12_inv: Isometry3<T>,
    x3_inv: Isometry3<T>,
    base_inv: Isometry3<T>,
    right: Isometry3<T>,
    /// Limit violations are reported in degrees ([`ThreeC::with_degrees`]).
    degrees: bool,
    /// Rotation matrices of `base` and `tool`, and `(cos alpha_i, sin alpha_i)`, computed once:
    /// the forward kinematics judges every solution ([`ThreeC::inverse`]).
    base_r: Cols<T>,
    tool_r: Cols<T>,
    alpha_cs: [(T, T); 3],
    /// [`ThreeC::lengths`], kept up to date by the builders: every inverse needs the scale.
    length: T,
}

fn link_motion<T: RealField + Copy>(l: &Link<T>) -> Isometry3<T> {
    Isometry3::from_parts(
        Translation3::new(l.a, T::zero(), T::zero()),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), l.alpha),
    )
}

impl<T: RealField + Copy> ThreeC<T> {
    /// A robot from its three links, with identity base and tool, zero offsets, no limits and
    /// the default tolerances. Fails on non-finite values and parallel adjacent joint axes.
    pub fn new(links: [Link<T>; 3]) -> Result<Self> {
        Self::with_tolerances(links, &Tolerances::default())
    }

    /// [`ThreeC::new`] with explicit tolerances.
    pub fn with_tolerances(links: [Link<T>; 3], tol: &Tolerances<T>) -> Result<Self> {
        for (i, l) in links.iter().enumerate() {
            if !(l.alpha.is_finite() && l.a.is_finite()) {
                return Err(Error::NonFinite {
                    what: "link (alpha, a)",
                    index: i,
                });
            }
            if to_f64(l.a.abs()) > crate::screw::MAX_LENGTH {
                return Err(Error::LengthOutOfRange {
                    what: "link length a",
                    value: to_f64(l.a.abs()),
                    max: crate::screw::MAX_LENGTH,
                });
            }
        }
        let x1 = link_motion(&links[0]);
        let x12 = x1 * link_motion(&links[1]);
        let z = Vector3::z();
        let line = |m: &Isometry3<T>| Line::new(m.rotation * z, m.translation.vector);
        let lines = [Line::z_axis(), line(&x1)?, line(&x12)?];
        let solver = GeneralizedDualSolver::with_tolerances(lines, tol)?;
        let robot = Self {
            links,
            base: Isometry3::identity(),
            tool: Isometry3::identity(),
            offsets: Joints::zero(),
            degrees: false,
            limits: [JointLimit::default(); 3],
            solver,
            x12_inv: x12.inverse(),
            x3_inv: link_motion(&links[2]).inverse(),
            base_inv: Isometry3::identity(),
            right: link_motion(&links[2]).inverse() * x12.inverse(),
            base_r: cols(&Matrix3::identity()),
            tool_r: cols(&Matrix3::identity()),
            alpha_cs: links.map(|l| (l.alpha.cos(), l.alpha.sin())),
            length: T::zero(),
        };
        Ok(robot.with_lengths())
    }

    /// With [`ThreeC::lengths`] computed for the current parts.
    fn with_lengths(mut self) -> Self {
        self.length = self.lengths();
        self
    }

    /// With a base transform, checked as every rigid motion is ([`check_motion`]).
    pub fn with_base(mut self, base: Isometry3<T>) -> Result<Self> {
        let base = check_motion(&base, "base", self.solver.tolerances())?;
        self.base = base;
        self.base_inv = base.inverse();
        self.base_r = cols(base.rotation.to_rotation_matrix().matrix());
        Ok(self.with_lengths())
    }

    /// With a tool transform, checked as every rigid motion is ([`check_motion`]).
    pub fn with_tool(mut self, tool: Isometry3<T>) -> Result<Self> {
        let tool = check_motion(&tool, "tool", self.solver.tolerances())?;
        self.tool = tool;
        self.right = tool.inverse() * self.x3_inv * self.x12_inv;
        self.tool_r = cols(tool.rotation.to_rotation_matrix().matrix());
        Ok(self.with_lengths())
    }

    /// With joint offsets: `theta_i = q_i + offsets.angles[i]`, `d_i = s_i + offsets.slides[i]`.
    /// Fails on non-finite offsets.
    pub fn with_offsets(mut self, offsets: Joints<T>) -> Result<Self> {
        crate::rotation::check_finite(&offsets.angles, "joint angle offsets")?;
        crate::rotation::check_finite(&offsets.slides, "joint slide offsets")?;
        let big = offsets.slides.iter().fold(T::zero(), |m, d| m.max(d.abs()));
        if to_f64(big) > crate::screw::MAX_LENGTH {
            return Err(Error::LengthOutOfRange {
                what: "joint slide offsets",
                value: to_f64(big),
                max: crate::screw::MAX_LENGTH,
            });
        }
        self.offsets = offsets;
        Ok(self.with_lengths())
    }

    /// With joint limits (on the user's joint values). Fails on non-finite bounds and
    /// `min > max`.
    pub fn with_limits(mut self, limits: [JointLimit<T>; 3]) -> Result<Self> {
        for l in &limits {
            for r in [l.angle, l.slide].into_iter().flatten() {
                crate::rotation::check_finite(&r, "joint limit")?;
                if r[0] > r[1] {
                    return Err(Error::BadLimit {
                        min: to_f64(r[0]),
                        max: to_f64(r[1]),
                    });
                }
            }
        }
        self.limits = limits;
        Ok(self)
    }

    /// With limit violations reported in degrees (`true`, as a robot description with
    /// `degrees = true` is built) or radians. The robot itself works in radians.
    pub fn with_degrees(mut self, degrees: bool) -> Self {
        self.degrees = degrees;
        self
    }

    /// Whether limit violations are reported in degrees.
    pub fn degrees(&self) -> bool {
        self.degrees
    }

    /// The links.
    pub fn links(&self) -> [Link<T>; 3] {
        self.links
    }

    /// The base transform.
    pub fn base(&self) -> Isometry3<T> {
        self.base
    }

    /// The tool transform.
    pub fn tool(&self) -> Isometry3<T> {
        self.tool
    }

    /// The joint offsets.
    pub fn offsets(&self) -> Joints<T> {
        self.offsets
    }

    /// The joint limits.
    pub fn limits(&self) -> [JointLimit<T>; 3] {
        self.limits
    }

    /// The tolerances in use (those the robot was built with).
    pub fn tolerances(&self) -> &Tolerances<T> {
        self.solver.tolerances()
    }

    /// The joint lines at the zero configuration, in the base frame (without `base`).
    pub fn joint_lines(&self) -> [Line<T>; 3] {
        self.solver.lines()
    }

    /// Forward kinematics: the pose `E` of the chain for joint values `j`
    /// (`E = base Z_1 X_1 Z_2 X_2 Z_3 X_3 tool`, see [`ThreeC::frames`]).
    pub fn forward(&self, j: &Joints<T>) -> Isometry3<T> {
        let (r, p) = self.chain(&self.dh_trig(j), &self.dh_slides(j));
        isometry(&to_matrix(&r), &Vector3::from(p))
    }

    /// `(sin theta_i, cos theta_i)` of the DH angles of `j` (offsets applied).
    fn dh_trig(&self, j: &Joints<T>) -> Trig<T> {
        core::array::from_fn(|i| (j.angles[i] + self.offsets.angles[i]).sin_cos())
    }

    /// The DH slides `d_i` of `j` (offsets applied).
    fn dh_slides(&self, j: &Joints<T>) -> [T; 3] {
        core::array::from_fn(|i| j.slides[i] + self.offsets.slides[i])
    }

    /// The forward kinematics from the sines and cosines of the DH angles and the DH slides, as
    /// the columns of the rotation and the translation: the chain walked with rotation columns,
    /// where a joint or a link mixes two of them (cheaper than products of quaternion
    /// isometries). [`ThreeC::inverse`] judges every solution with it, on the sines and cosines
    /// its solver computed for the same angles.
    fn chain(&self, trig: &Trig<T>, d: &[T; 3]) -> (Cols<T>, [T; 3]) {
        let (mut r, mut p) = (self.base_r, self.base.translation.vector.into());
        for i in 0..3 {
            joint_step(&mut r, &mut p, trig[i], d[i]);
            self.link_step(&mut r, &mut p, i);
        }
        self.tool_step(&r, &p)
    }

    /// `F <- F R_x(alpha_i) T_x(a_i)`.
    fn link_step(&self, r: &mut Cols<T>, p: &mut [T; 3], i: usize) {
        let (c, s) = self.alpha_cs[i];
        let a = self.links[i].a;
        let [x, y, z] = *r;
        for k in 0..3 {
            p[k] += x[k] * a;
            r[1][k] = y[k] * c + z[k] * s;
            r[2][k] = z[k] * c - y[k] * s;
        }
    }

    /// `E = F tool`: the rotation `R R_tool` and the translation `p + R t_tool`, each column
    /// summed in the order of a matrix product.
    fn tool_step(&self, r: &Cols<T>, p: &[T; 3]) -> (Cols<T>, [T; 3]) {
        let times = |v: &[T; 3]| -> [T; 3] {
            core::array::from_fn(|k| r[0][k] * v[0] + r[1][k] * v[1] + r[2][k] * v[2])
        };
        let t = times(&self.tool.translation.vector.into());
        (
            self.tool_r.map(|c| times(&c)),
            core::array::from_fn(|k| p[k] + t[k]),
        )
    }

    /// Every frame along the chain for joint values `j` (what a drawing of the robot needs):
    /// `F_0 = base`, `J_i = F_(i-1) Z_i` and `F_i = J_i X_i`, and `E = F_3 tool`. Joint axis `i`
    /// is the `z` axis of `F_(i-1)`, and also of `J_i`, whose origin has slid `d_i` along it.
    /// Walked as [`ThreeC::forward`] is, so `frames(j).tool == forward(j)`.
    pub fn frames(&self, j: &Joints<T>) -> Frames<T> {
        let (trig, d) = (self.dh_trig(j), self.dh_slides(j));
        let (mut r, mut p) = (self.base_r, self.base.translation.vector.into());
        let frame = |r: &Cols<T>, p: &[T; 3]| isometry(&to_matrix(r), &Vector3::from(*p));
        let mut joints = [self.base; 3];
        let mut links = [self.base; 3];
        for i in 0..3 {
            joint_step(&mut r, &mut p, trig[i], d[i]);
            joints[i] = frame(&r, &p);
            self.link_step(&mut r, &mut p, i);
            links[i] = frame(&r, &p);
        }
        let (r, p) = self.tool_step(&r, &p);
        Frames {
            base: self.base,
            joints,
            links,
            tool: frame(&r, &p),
        }
    }

    /// Inverse kinematics of a 4x4 homogeneous pose, after checking it ([`check_rigid`]).
    pub fn inverse_matrix(&self, pose: &Matrix4<T>) -> Result<Inverse<T>> {
        Ok(self.inverse(&check_rigid(pose, self.solver.tolerances())?))
    }

    /// Inverse kinematics: every solution, checked against the limits (module docs). Without an
    /// exact solution: the orientation-first nearest; see [`crate::nearest`] for the
    /// pose-metric nearest ([`ThreeC::nearest_in_pose`]).
    pub fn inverse(&self, pose: &Isometry3<T>) -> Inverse<T> {
        let target = self.base_inv * pose * self.right;
        // Every solution is judged once, through the forward kinematics against `pose` at the
        // robot's scale: the pose is what the caller compares with, and the tool's lever arm
        // makes a residual in the solver's frame differ from it.
        let judge = PoseJudge {
            robot: self,
            pose_r: cols(pose.rotation.to_rotation_matrix().matrix()),
            pose_t: pose.translation.vector.into(),
            scale: self.scale(pose),
        };
        let outcome = self.remove_offsets(self.solver.decompose_judged(&target, &judge));
        let mut checked = [None, None];
        for (slot, set) in checked.iter_mut().zip(outcome.sets()) {
            *slot = Some(self.check_solution(&outcome, set, pose));
        }
        Inverse {
            outcome,
            checked,
            pose: *pose,
        }
    }

    /// The lengths of the robot: link lengths, base and tool translations and slide offsets
    /// (max-abs sizes).
    fn lengths(&self) -> T {
        self.links.iter().fold(
            self.base.translation.vector.amax()
                + self.tool.translation.vector.amax()
                + self
                    .offsets
                    .slides
                    .iter()
                    .fold(T::zero(), |m, d| m.max(d.abs())),
            |acc, l| acc + l.a.abs(),
        )
    }

    /// The scale of the inverse-kinematics problem for `pose`
    /// ([`crate::tolerance::motion_scale`]): the pose's translation and the robot's lengths
    /// (links, base, tool, slide offsets), over the smallest sine of adjacent joint axes.
    pub fn scale(&self, pose: &Isometry3<T>) -> T {
        crate::tolerance::motion_scale(pose.translation.vector.amax() + self.length, T::one())
            * self.solver.rotation_solver().scale()
    }

    /// Whether a [`crate::screw::motion_residual`] of the forward kinematics against `pose`
    /// is exact ([`Tolerances::is_exact`] at [`ThreeC::scale`]): the bound every solution
    /// [`ThreeC::inverse`] returns meets.
    pub fn is_exact(&self, residual: T, pose: &Isometry3<T>) -> bool {
        self.solver
            .tolerances()
            .is_exact(residual, self.scale(pose))
    }

    /// The twist `(omega, v)` of the end effector in the frame of the base's parent, for joint
    /// values `j` and joint rates `r` (`angles` = `theta'`, `slides` = `d'`): `v` is the
    /// velocity of the moving point at the origin. By transference ([`crate::rates::twist`]) on
    /// the joint lines, carried through `base`.
    pub fn twist(&self, j: &Joints<T>, r: &Joints<T>) -> (Vector3<T>, Vector3<T>) {
        let screws = self.dh_screws(j);
        let rates = core::array::from_fn(|i| Screw::new(r.angles[i], r.slides[i]));
        let (w, v) = crate::rates::twist(&self.solver, &screws, &rates);
        let rb = self.base.rotation;
        let w = rb * w;
        (w, rb * v + self.base.translation.vector.cross(&w))
    }

    /// The joint rates for an end-effector twist (the inverse of [`ThreeC::twist`]); singular
    /// configurations are reported, see [`crate::rates::JointRates`].
    pub fn joint_rates(
        &self,
        j: &Joints<T>,
        omega: &Vector3<T>,
        v: &Vector3<T>,
    ) -> crate::rates::JointRates<T> {
        // Back into the base frame: omega_b = R_b^T omega, v_b = R_b^T (v - t_b x omega).
        let rb = self.base.rotation;
        let wb = rb.inverse() * omega;
        let vb = rb.inverse() * (v - self.base.translation.vector.cross(omega));
        crate::rates::joint_rates(
            &self.solver,
            &self.dh_screws(j),
            &wb,
            &vb,
            self.solver.tolerances().rank,
        )
    }

    /// Joint values as screws about the solver's lines (offsets applied).
    fn dh_screws(&self, j: &Joints<T>) -> [Screw<T>; 3] {
        core::array::from_fn(|i| {
            Screw::new(
                j.angles[i] + self.offsets.angles[i],
                j.slides[i] + self.offsets.slides[i],
            )
        })
    }

    /// Solver screws (DH angles and slides, offsets included) as joint variables: the
    /// inverse of [`ThreeC::dh_screws`], angles wrapped.
    fn without_offsets(&self, s: [Screw<T>; 3]) -> [Screw<T>; 3] {
        core::array::from_fn(|i| {
            Screw::new(
                wrap(s[i].angle - self.offsets.angles[i]),
                s[i].slide - self.offsets.slides[i],
            )
        })
    }

    /// Removes the offsets from every screw of a decomposition.
    fn remove_offsets(&self, g: GeneralizedDual<T>) -> GeneralizedDual<T> {
        let off = |s: [Screw<T>; 3]| self.without_offsets(s);
        match g {
            GeneralizedDual::Regular { sets } => GeneralizedDual::Regular {
                sets: sets.map(off),
            },
            GeneralizedDual::Single {
                set,
                other,
                other_residual,
            } => GeneralizedDual::Single {
                set: off(set),
                other: off(other),
                other_residual,
            },
            GeneralizedDual::DoubleRoot { set, free_slides } => GeneralizedDual::DoubleRoot {
                set: off(set),
                free_slides,
            },
            GeneralizedDual::GimbalLock(mut lock) => {
                lock.sets = lock.sets.map(off);
                // a1 + s a3 = v in DH angles becomes q1 + s q3 = v - o1 - s o3.
                let s: T = lock.rotation.combination.sign();
                let o = self.offsets.angles;
                lock.rotation.value = wrap(lock.rotation.value - o[0] - s * o[2]);
                lock.rotation.representative = off(lock
                    .rotation
                    .representative
                    .map(|a| Screw::new(a, T::zero())))
                .map(|x| x.angle);
                GeneralizedDual::GimbalLock(lock)
            }
            GeneralizedDual::Unreachable { nearest, residual } => GeneralizedDual::Unreachable {
                nearest: off(nearest),
                residual,
            },
        }
    }
}

/// Judges a solver set (DH angles and slides, offsets included) by the forward kinematics
/// ([`ThreeC::forward`], what a caller checks an answer with) against the pose: composing the
/// screws in the solver's frame rounds differently, by up to the bound itself next to a lock.
struct PoseJudge<'a, T: RealField + Copy> {
    robot: &'a ThreeC<T>,
    /// The pose's rotation columns and translation, taken once.
    pose_r: Cols<T>,
    pose_t: [T; 3],
    scale: T,
}

impl<T: RealField + Copy> Judge<T> for PoseJudge<'_, T> {
    fn residual(&self, set: &[Screw<T>; 3]) -> T {
        self.residual_trig(set, &set.map(|s| s.angle.sin_cos()))
    }
    fn residual_trig(&self, set: &[Screw<T>; 3], trig: &Trig<T>) -> T {
        let (r, p) = self
            .robot
            .chain(trig, &[set[0].slide, set[1].slide, set[2].slide]);
        // The entries in the order of `parts_residual` (rotation column by column, then the
        // translation), so that a non-finite one is reported as there.
        let mut d = [T::zero(); 12];
        for c in 0..3 {
            for k in 0..3 {
                d[3 * c + k] = r[c][k] - self.pose_r[c][k];
            }
            d[9 + c] = p[c] - self.pose_t[c];
        }
        crate::screw::max_abs(&d)
    }
    fn is_exact(&self, residual: T) -> bool {
        self.robot
            .solver
            .tolerances()
            .is_exact(residual, self.scale)
    }
    fn scale(&self) -> T {
        self.scale
    }
    fn tolerances(&self) -> &Tolerances<T> {
        self.robot.solver.tolerances()
    }
}

/// A rotation matrix as its three columns: the forward kinematics mixes columns.
type Cols<T> = [[T; 3]; 3];

fn cols<T: RealField + Copy>(m: &Matrix3<T>) -> Cols<T> {
    core::array::from_fn(|c| core::array::from_fn(|r| m[(r, c)]))
}

fn to_matrix<T: RealField + Copy>(c: &Cols<T>) -> Matrix3<T> {
    Matrix3::from_fn(|r, k| c[k][r])
}

/// `F <- F R_z(theta) T_z(d)`, from `(sin theta, cos theta)`.
fn joint_step<T: RealField + Copy>(r: &mut Cols<T>, p: &mut [T; 3], (s, c): (T, T), d: T) {
    let [x, y, z] = *r;
    for k in 0..3 {
        p[k] += z[k] * d;
        r[0][k] = x[k] * c + y[k] * s;
        r[1][k] = y[k] * c - x[k] * s;
    }
}

/// The isometry of a rotation matrix (orthonormal to rounding) and a translation.
fn isometry<T: RealField + Copy>(r: &Matrix3<T>, p: &Vector3<T>) -> Isometry3<T> {
    Isometry3::from_parts(
        Translation3::from(*p),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*r)),
    )
}
