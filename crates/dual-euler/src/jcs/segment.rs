//! A segment's pose from its landmarks.

use super::description::SegmentDescription;
use super::{JcsError, Side};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// Below this `|secondary x primary| / (|secondary| |primary|)` the two directions of a
/// construction are taken as parallel and the frame as undefined (an invalid frame, not a
/// frame of rounding noise): markers within a millimetre at a metre.
const PARALLEL_SINE: f64 = 1e-6;

impl SegmentDescription {
    /// Checks the construction: two different axes, each with a direction.
    pub(super) fn check(&self, name: &str) -> Result<(), JcsError> {
        let what = |k: &str| alloc::format!("segment {name}, {k}");
        let p = self.primary.check(&what("primary"))?;
        let s = self.secondary.check(&what("secondary"))?;
        if p == s {
            return Err(JcsError::Malformed {
                what: what("secondary"),
                why: alloc::format!("the same axis as the primary ({})", self.primary.axis),
            });
        }
        Ok(())
    }

    /// Every landmark the segment reads.
    pub fn landmarks(&self) -> impl Iterator<Item = &str> {
        self.origin
            .names()
            .chain(self.primary.names())
            .chain(self.secondary.names())
    }

    /// The segment's pose in the lab on `side`: rotation columns its `X`, `Y`, `Z` axes, the
    /// origin its translation. `None` when a landmark is missing or the directions are
    /// (nearly) parallel or zero.
    pub fn pose(
        &self,
        side: Side,
        landmark: &impl Fn(&str) -> Option<Vector3<f64>>,
    ) -> Option<Isometry3<f64>> {
        let left = side == Side::Left;
        let origin = self.origin.resolve(landmark)?;
        let p = self.primary.direction(left, landmark)?;
        let s = self.secondary.direction(left, landmark)?;
        let (pa, sa) = (
            super::description::axis_of(&self.primary.axis, "").ok()?,
            super::description::axis_of(&self.secondary.axis, "").ok()?,
        );
        let (pn, sn) = (p.norm(), s.norm());
        if !(pn > 0.0 && sn > 0.0) || p.cross(&s).norm() <= PARALLEL_SINE * pn * sn {
            return None;
        }
        let e_p = p / pn;
        let e_s = (s - e_p * e_p.dot(&s)).normalize();
        // The third axis: right-handed, X x Y = Z cyclically.
        let third = 3 - pa.index() - sa.index();
        let cyclic = (pa.index() + 1) % 3 == sa.index();
        let e_t = if cyclic {
            e_p.cross(&e_s)
        } else {
            e_s.cross(&e_p)
        };
        let mut m = Matrix3::zeros();
        m.set_column(pa.index(), &e_p);
        m.set_column(sa.index(), &e_s);
        m.set_column(third, &e_t);
        let r = Rotation3::from_matrix_unchecked(m);
        Some(Isometry3::from_parts(
            Translation3::from(origin),
            UnitQuaternion::from_rotation_matrix(&r),
        ))
    }
}
