//! The description of a robot as data (TOML or JSON): what a robot file holds, and the robot
//! it builds in any float type with any tolerances.

use super::*;

/// The serializable description of a 3C robot (TOML or JSON), for files and the batch protocol.
///
/// ```toml
/// degrees = true                 # alpha, angle offsets and angle limits in degrees
/// links = [{ alpha = -30, a = 35 }, { alpha = 70, a = 0 }, { alpha = 0, a = 30 }]
/// tool = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 50], [0, 0, 0, 1]]   # row-major 4x4
/// ```
///
/// `base` and `tool` are optional row-major 4x4 matrices, `offsets` optional [`Joints`],
/// `limits` an optional list of three [`JointLimit`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RobotDescription {
    /// Angles in the description are in degrees (default: radians).
    #[cfg_attr(feature = "serde", serde(default))]
    pub degrees: bool,
    /// The three links.
    pub links: [Link<f64>; 3],
    /// Base transform, row-major 4x4.
    #[cfg_attr(feature = "serde", serde(default))]
    pub base: Option<[[f64; 4]; 4]>,
    /// Tool transform, row-major 4x4.
    #[cfg_attr(feature = "serde", serde(default))]
    pub tool: Option<[[f64; 4]; 4]>,
    /// Joint offsets.
    #[cfg_attr(feature = "serde", serde(default))]
    pub offsets: Option<Joints<f64>>,
    /// Joint limits.
    #[cfg_attr(feature = "serde", serde(default))]
    pub limits: Option<[JointLimit<f64>; 3]>,
}

fn matrix(rows: &[[f64; 4]; 4]) -> Matrix4<f64> {
    Matrix4::from_fn(|r, c| rows[r][c])
}

impl RobotDescription {
    /// Builds the robot in `f64` with the default tolerances ([`RobotDescription::build_with`]).
    pub fn build(&self) -> Result<ThreeC<f64>> {
        self.build_with(&Tolerances::default())
    }

    /// Builds the robot in `T` with tolerances `tol`, checking every part: angles in degrees
    /// converted to radians in `f64`, then every value converted to `T` (so the `f32` robot
    /// of a description is the `f64` one rounded once), base and tool checked as rigid motions
    /// with `tol`.
    pub fn build_with<T: RealField + Copy>(&self, tol: &Tolerances<T>) -> Result<ThreeC<T>> {
        let k = if self.degrees {
            core::f64::consts::PI / 180.0
        } else {
            1.0
        };
        let cv = nalgebra::convert::<f64, T>;
        let links = self.links.map(|l| Link::new(cv(l.alpha * k), cv(l.a)));
        let mut robot = ThreeC::with_tolerances(links, tol)?.with_degrees(self.degrees);
        let rigid = |rows: &[[f64; 4]; 4]| check_rigid(&matrix(rows).map(cv), tol);
        if let Some(b) = &self.base {
            robot = robot.with_base(rigid(b)?)?;
        }
        if let Some(t) = &self.tool {
            robot = robot.with_tool(rigid(t)?)?;
        }
        if let Some(o) = &self.offsets {
            robot = robot.with_offsets(Joints {
                angles: o.angles.map(|a| cv(a * k)),
                slides: o.slides.map(cv),
            })?;
        }
        if let Some(l) = &self.limits {
            robot = robot.with_limits(l.map(|j| JointLimit {
                angle: j.angle.map(|r| r.map(|a| cv(a * k))),
                slide: j.slide.map(|r| r.map(cv)),
            }))?;
        }
        Ok(robot)
    }

    /// The description of a robot, in radians (`degrees = false`): the values converted to
    /// degrees and back would not always round-trip exactly. The robot's unit for limit
    /// violations ([`ThreeC::with_degrees`]) is therefore not carried.
    pub fn of(robot: &ThreeC<f64>) -> Self {
        let rows = |m: &Isometry3<f64>| {
            let h = m.to_homogeneous();
            core::array::from_fn(|r| core::array::from_fn(|c| h[(r, c)]))
        };
        Self {
            degrees: false,
            links: robot.links,
            base: Some(rows(&robot.base)),
            tool: Some(rows(&robot.tool)),
            offsets: Some(robot.offsets),
            limits: Some(robot.limits),
        }
    }
}
