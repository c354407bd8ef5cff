//! `dual-euler series`: a CSV of poses in, a CSV of angles (and slides) out, each frame's
//! solution followed from the previous frame's with [`dual_euler::continuity`].
//!
//! # Input columns
//! One pose per row, the time first. The layout is read from the number of columns:
//!
//! | columns | layout |
//! |---|---|
//! | 5 | `t, qx, qy, qz, qw` (unit quaternion) |
//! | 8 | `t, qx, qy, qz, qw, x, y, z` (unit quaternion, then translation) |
//! | 10 | `t, m00, m01, m02, m10, ..., m22` (rotation matrix, row-major) |
//! | 13 | `t, m00, m01, m02, m03, m10, ..., m23` (the 3x4 `[R | t]`, row-major) |
//!
//! A first row whose first cell is the name `t` (or `time`, any case) and whose cells are all
//! names (none a number) is a header and is skipped ([`is_header`]); any other row is data.
//! A quaternion is read by the header's names ([`Columns::from_header`]): the columns `qx`,
//! `qy`, `qz`, `qw` (any case, in any order: `t,qw,qx,qy,qz` is read w first), the translation
//! the other three columns in their order. Without a header it is `x, y, z, w` (SciPy's order),
//! or `w, x, y, z` with `--scalar-first`. A header of 5 or 8 columns without those four names,
//! or with some of them or one twice, is refused; so is `--scalar-first` against a header
//! that names `qw` after `qx`.
//! Blank lines and lines starting with `#` are skipped. Rotation-only targets (`--convention`,
//! `--axes`) ignore the translation.
//!
//! # Output columns
//! `t, a1, a2, a3[, d1, d2, d3], kind, residual`: `kind` is the library's outcome name
//! ([`dual_euler::Kind::name`]), `residual` is the nearest solution's residual for unreachable
//! answers, a gimbal lock's ([`dual_euler::GimbalLock::residual`]) and empty for the other
//! exact ones. As `batch` answers a bad line in-band, a bad row
//! (not numbers, a wrong number of columns, a non-finite time, not a rotation) gets its own row
//! with kind `invalid` and empty values, its message goes to standard error, and the run goes on;
//! a robot pose with no solution within the joint limits gets kind `outside_limits`.

use dual_euler::Kind;
use dual_euler::outcome::Outcome;
use dual_euler::problem::{Input, InputKind, Set, Solver};
use dual_euler::rotation::{check_rotation, check_unit_quaternion};
use dual_euler::screw::{Screw, check_rigid};
use nalgebra::{Matrix3, Matrix4, Quaternion};

/// One output row.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The time column, as read.
    pub t: f64,
    /// The angles, unwrapped (continuous, not reduced to `(-pi, pi]`), in radians.
    pub angles: [f64; 3],
    /// The slides, for screw and robot targets.
    pub slides: Option<[f64; 3]>,
    /// The outcome, or why the row has none.
    pub kind: RowKind,
    /// The residual of the nearest solution when the pose is unreachable, of a gimbal lock.
    pub residual: Option<f64>,
}

/// What a row says: the library's outcome, or why it has none.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RowKind {
    /// The decomposition's kind.
    Outcome(Kind),
    /// A bad row (its message went to standard error).
    Invalid,
}

impl RowKind {
    /// The `kind` column.
    pub fn name(self) -> &'static str {
        match self {
            RowKind::Outcome(k) => k.name(),
            RowKind::Invalid => Kind::Invalid.name(),
        }
    }

    /// Whether the row has values to draw.
    pub fn has_values(self) -> bool {
        matches!(self, RowKind::Outcome(_))
    }
}

impl Row {
    /// The row of a bad input row: the time when it is one, no values.
    pub fn invalid(t: f64, slides: bool) -> Self {
        Row {
            t,
            angles: [f64::NAN; 3],
            slides: slides.then_some([f64::NAN; 3]),
            kind: RowKind::Invalid,
            residual: None,
        }
    }
}

/// Where a quaternion row's numbers are (indices after the time).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Columns {
    /// No header: `x, y, z, w` then the translation, or `w, x, y, z` with `scalar_first`.
    Positional {
        /// `w` first.
        scalar_first: bool,
    },
    /// The header's names: the indices of `x, y, z, w` and of the translation's `x, y, z`;
    /// a quaternion row has as many numbers as the header has names after `t`.
    Named {
        /// Indices of `qx, qy, qz, qw`.
        quaternion: [usize; 4],
        /// Indices of the translation (the other three columns), with 8 columns.
        translation: Option<[usize; 3]>,
        /// The header's columns after `t`.
        len: usize,
    },
    /// A header that names no quaternion columns (a matrix layout): a quaternion row is bad.
    Unnamed,
}

const QUATERNION_NAMES: [&str; 4] = ["qx", "qy", "qz", "qw"];

const EXPECTED: &str = "a quaternion's columns are named qx,qy,qz,qw, in any order: \
                        t,qx,qy,qz,qw (SciPy's order), t,qw,qx,qy,qz (scalar first), and \
                        ,x,y,z for a translation";

impl Columns {
    /// The layout a header names (`record` is a header, [`is_header`]); `scalar_first` is
    /// `--scalar-first`, refused when the header names `qw` after `qx`.
    pub fn from_header(record: &csv::StringRecord, scalar_first: bool) -> Result<Self, String> {
        let names: Vec<&str> = record.iter().skip(1).map(str::trim).collect();
        let text = record.iter().map(str::trim).collect::<Vec<_>>().join(",");
        let at = |q: &str| -> Vec<usize> {
            (0..names.len())
                .filter(|&i| names[i].eq_ignore_ascii_case(q))
                .collect()
        };
        let found = QUATERNION_NAMES.map(at);
        if found.iter().all(Vec::is_empty) {
            if names.len() == 4 || names.len() == 7 {
                return Err(format!(
                    "the header {text:?} has the columns of a quaternion and names none: {EXPECTED}"
                ));
            }
            return Ok(Columns::Unnamed);
        }
        if found.iter().any(|f| f.len() != 1) || !(names.len() == 4 || names.len() == 7) {
            return Err(format!(
                "the header {text:?} is ambiguous: {EXPECTED} (5 or 8 columns, each name once)"
            ));
        }
        let quaternion = found.map(|f| f[0]);
        if scalar_first && quaternion[3] > quaternion[0] {
            return Err(format!(
                "--scalar-first says w first, and the header {text:?} names qw after qx: the \
                 header's names say the order; drop --scalar-first"
            ));
        }
        let rest: Vec<usize> = (0..names.len())
            .filter(|i| !quaternion.contains(i))
            .collect();
        Ok(Columns::Named {
            quaternion,
            translation: (rest.len() == 3).then(|| [rest[0], rest[1], rest[2]]),
            len: names.len(),
        })
    }

    /// The quaternion's `[x, y, z, w]` and translation indices for a row of `n` numbers.
    fn indices(self, n: usize) -> Result<([usize; 4], [usize; 3]), String> {
        match self {
            Columns::Positional {
                scalar_first: false,
            } => Ok(([0, 1, 2, 3], [4, 5, 6])),
            Columns::Positional { scalar_first: true } => Ok(([1, 2, 3, 0], [4, 5, 6])),
            Columns::Named {
                quaternion,
                translation,
                len,
            } => {
                if n != len {
                    return Err(format!(
                        "{} columns, and the header names {}",
                        n + 1,
                        len + 1
                    ));
                }
                Ok((quaternion, translation.unwrap_or([4, 5, 6])))
            }
            Columns::Unnamed => Err(format!(
                "{} columns: a quaternion, and the header names no quaternion columns: {EXPECTED}",
                n + 1
            )),
        }
    }
}

/// A pose from one row's numbers after the time (module docs for the layouts), the quaternion
/// read where `columns` says: the 4x4 homogeneous matrix, the rotation part checked only by the
/// decomposition that takes it.
pub fn pose(values: &[f64], columns: Columns) -> Result<Matrix4<f64>, String> {
    let mut m = Matrix4::identity();
    match values.len() {
        4 | 7 => {
            let ([x, y, z, w], t) = columns.indices(values.len())?;
            let q = Quaternion::new(values[w], values[x], values[y], values[z]);
            let u = check_unit_quaternion(&q, &Default::default()).map_err(|e| e.to_string())?;
            m.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(u.to_rotation_matrix().matrix());
            if values.len() == 7 {
                for i in 0..3 {
                    m[(i, 3)] = values[t[i]];
                }
            }
        }
        9 => {
            let r = Matrix3::from_row_slice(values);
            m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        }
        12 => {
            for i in 0..3 {
                for j in 0..4 {
                    m[(i, j)] = values[4 * i + j];
                }
            }
        }
        n => {
            return Err(format!(
                "{} columns: expected 5 (t and a quaternion), 8 (and a translation), 10 (t and a \
                 3x3 matrix) or 13 (t and a 3x4 matrix)",
                n + 1
            ));
        }
    }
    Ok(m)
}

/// Follows a motion frame by frame with any problem of the registry
/// ([`Solver::first`], [`Solver::follow`]).
pub struct Follower {
    solver: Solver<f64>,
    prev: Option<Set<f64>>,
}

impl Follower {
    /// A follower; `start` (angles, then slides for a problem of rigid motions) is taken as the
    /// frame before the first, otherwise the first frame takes its first solution.
    pub fn new(solver: Solver<f64>, start: Option<&[f64]>) -> Result<Self, String> {
        let slides = solver.input() == InputKind::Motion;
        let prev = match start {
            None => None,
            Some(s) if slides => {
                if s.len() != 6 {
                    return Err(format!(
                        "--start: expected 6 numbers (three angles, three slides), got {}",
                        s.len()
                    ));
                }
                Some(core::array::from_fn(|i| Screw::new(s[i], s[i + 3])))
            }
            Some(s) => {
                if s.len() != 3 {
                    return Err(format!(
                        "--start: expected 3 numbers (three angles), got {}",
                        s.len()
                    ));
                }
                Some(core::array::from_fn(|i| Screw::new(s[i], 0.0)))
            }
        };
        Ok(Self { solver, prev })
    }

    /// Whether the output has slides: the problem decomposes rigid motions.
    pub fn has_slides(&self) -> bool {
        self.solver.input() == InputKind::Motion
    }

    /// The next frame's row: the pose checked (its rotation block for a problem of rotations),
    /// decomposed, and followed from the previous frame's solution. A robot's frame with no
    /// solution within the joint limits has no values, and the library's kind for a followed
    /// frame ([`dual_euler::three_c::Inverse::followed_kind`]): `outside_limits` when the pose
    /// has exact solutions, `unreachable` when it has none.
    pub fn next(&mut self, t: f64, pose: &Matrix4<f64>) -> Result<Row, String> {
        let tol = Default::default();
        let input = match self.solver.input() {
            InputKind::Rotation => {
                let rotation = pose.fixed_view::<3, 3>(0, 0).into_owned();
                Input::Rotation(check_rotation(&rotation, &tol).map_err(|e| e.to_string())?)
            }
            InputKind::Motion => Input::Motion(check_rigid(pose, &tol).map_err(|e| e.to_string())?),
        };
        let answer = self.solver.decompose(&input).map_err(|e| e.to_string())?;
        let next = match &self.prev {
            Some(p) => self.solver.follow(&input, p, &answer),
            None => self.solver.first(&answer),
        };
        let kind = match answer.three_c() {
            Some(ik) => ik.followed_kind(next.is_some()),
            None => answer.kind(),
        };
        let slides = self.has_slides();
        let nan = [f64::NAN; 3];
        if next.is_some() {
            self.prev = next;
        }
        Ok(Row {
            t,
            angles: next.map_or(nan, |s| s.map(|x| x.angle)),
            slides: slides.then(|| next.map_or(nan, |s| s.map(|x| x.slide))),
            kind: RowKind::Outcome(kind),
            residual: answer.residual(),
        })
    }
}

/// Parses one CSV record into numbers, or says which cell is not one.
pub fn numbers(record: &csv::StringRecord) -> Result<Vec<f64>, String> {
    if record.is_empty() {
        return Err("an empty row".into());
    }
    record
        .iter()
        .enumerate()
        .map(|(i, f)| {
            f.trim()
                .parse::<f64>()
                .map_err(|_| format!("column {} is not a number: {f:?}", i + 1))
        })
        .collect()
}

/// Whether a record is a header: its first cell is the name `t` or `time` (any case) and no
/// cell is a number. A data row with a typo is not one.
pub fn is_header(record: &csv::StringRecord) -> bool {
    let first = record.get(0).unwrap_or("").trim();
    (first.eq_ignore_ascii_case("t") || first.eq_ignore_ascii_case("time"))
        && record.iter().all(|f| {
            let f = f.trim();
            f.parse::<f64>().is_err() && f.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        })
}

/// The output header.
pub fn header(slides: bool) -> Vec<&'static str> {
    if slides {
        vec!["t", "a1", "a2", "a3", "d1", "d2", "d3", "kind", "residual"]
    } else {
        vec!["t", "a1", "a2", "a3", "kind", "residual"]
    }
}

/// A number cell: the shortest text that reads back to the same `f64`, with an exponent for
/// very large or small magnitudes (`1e308`, not 309 digits).
fn cell(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && a.is_finite() && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

/// One output record; angles in degrees when `degrees`. A row without values has empty cells
/// (and an empty time when the time was not a number).
pub fn record(row: &Row, degrees: bool) -> Vec<String> {
    let angle = |a: f64| crate::units::angle_out(a, degrees);
    let value = |x: f64| {
        if row.kind.has_values() {
            cell(x)
        } else {
            String::new()
        }
    };
    let mut out = vec![if row.t.is_nan() {
        String::new()
    } else {
        cell(row.t)
    }];
    out.extend(row.angles.iter().map(|a| value(angle(*a))));
    if let Some(d) = row.slides {
        out.extend(d.iter().map(|x| value(*x)));
    }
    out.push(row.kind.name().to_string());
    out.push(row.residual.map(|r| r.to_string()).unwrap_or_default());
    out
}
