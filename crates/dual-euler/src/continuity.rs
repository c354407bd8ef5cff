//! Following a motion: from one frame to the next, choose the solution nearest the previous
//! frame's, unwrap its angles (no `2 pi` jumps), and pass through gimbal lock by taking the
//! family member nearest the previous frame.
//!
//! Distances are the largest per-angle difference. Unwrapping moves each angle by a multiple
//! of `2 pi` onto the value nearest the previous one, so the output is continuous but no longer
//! wrapped to `(-pi, pi]`.
//!
//! ```
//! use dual_euler::continuity::follow_euler;
//! use dual_euler::Convention;
//! let zxz = Convention::parse("ZXZ")?;
//! // The middle angle crosses zero: the primary set would jump (b >= 0 flips a and c by pi).
//! let mut prev = [0.1, -0.2, 1.2]; // the first frame, t = -0.2
//! for k in 0..=40 {
//!     let t = -0.2 + 0.01 * f64::from(k);
//!     let r = zxz.compose([0.3 + t, t, 1.0 - t]);
//!     let next = follow_euler(prev, &zxz.decompose(&r));
//!     assert!(prev.iter().zip(&next).all(|(a, b)| (a - b).abs() < 0.05), "{prev:?} {next:?}");
//!     prev = next;
//! }
//! # Ok::<(), dual_euler::Error>(())
//! ```

use crate::davenport::Davenport;
use crate::euler::{EulerAngles, GimbalLock};
use nalgebra::RealField;

/// `a + 2 pi k` nearest `prev`.
pub fn unwrap_angle<T: RealField + Copy>(prev: T, a: T) -> T {
    let tau = T::two_pi();
    a + ((prev - a) / tau).round() * tau
}

/// Each angle of `a` unwrapped onto the value nearest the same angle of `prev`.
pub fn unwrap<T: RealField + Copy>(prev: [T; 3], a: [T; 3]) -> [T; 3] {
    core::array::from_fn(|i| unwrap_angle(prev[i], a[i]))
}

fn distance<T: RealField + Copy>(a: &[T; 3], b: &[T; 3]) -> T {
    (0..3).fold(T::zero(), |acc, i| acc.max((a[i] - b[i]).abs()))
}

/// The set of `sets`, unwrapped, nearest `prev`; `None` when `sets` is empty.
pub fn nearest_set<T: RealField + Copy>(prev: [T; 3], sets: &[[T; 3]]) -> Option<[T; 3]> {
    sets.iter().map(|s| unwrap(prev, *s)).min_by(|a, b| {
        distance(a, &prev)
            .partial_cmp(&distance(b, &prev))
            .unwrap_or(core::cmp::Ordering::Equal)
    })
}

/// The member of a gimbal-lock family nearest `prev`: with `first + s third = value`, the
/// least-squares split `third = (prev_3 + s (value - prev_1)) / 2`, unwrapped.
pub fn lock_member<T: RealField + Copy>(prev: [T; 3], lock: &GimbalLock<T>) -> [T; 3] {
    let s: T = lock.combination.sign();
    let half: T = nalgebra::convert(0.5);
    // value - prev_1 taken on the branch nearest s (third - prev_3) = 0, that is near zero.
    let gap = unwrap_angle(T::zero(), lock.value - prev[0] - s * prev[2]);
    let third = prev[2] + s * gap * half;
    let first = prev[0] + gap * half;
    [first, unwrap_angle(prev[1], lock.representative[1]), third]
}

/// The standard Euler angles of the next frame nearest `prev` (either set, or the lock member).
pub fn follow_euler<T: RealField + Copy>(prev: [T; 3], next: &EulerAngles<T>) -> [T; 3] {
    match next {
        EulerAngles::Regular { primary, alternate } => {
            nearest_set(prev, &[*primary, *alternate]).unwrap_or(*primary)
        }
        EulerAngles::GimbalLock(lock) => lock_member(prev, lock),
    }
}

/// The generalized Euler angles of the next frame nearest `prev`; for an unreachable frame, its
/// nearest set (unwrapped).
pub fn follow_davenport<T: RealField + Copy>(prev: [T; 3], next: &Davenport<T>) -> [T; 3] {
    match next {
        Davenport::GimbalLock(lock) => lock_member(prev, lock),
        Davenport::Unreachable { nearest, .. } => unwrap(prev, *nearest),
        other => nearest_set(prev, other.sets()).unwrap_or(prev),
    }
}
