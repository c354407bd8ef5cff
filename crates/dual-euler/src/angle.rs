//! Angle helpers: reduction to one turn and unwrapping along a sequence.

use nalgebra::RealField;

/// Wraps an angle into `[-pi, pi]`: one turn for `[-3 pi, 3 pi]`, the hot case, kept inlinable
/// (a recursive version costs the Euler paths 45 instructions per call); any angle beyond it in
/// `wrap_far`.
#[inline(always)]
pub fn wrap<T: RealField + Copy>(x: T) -> T {
    let pi = T::pi();
    let three_pi = pi * nalgebra::convert(3.0);
    if x > pi {
        if x > three_pi {
            return wrap_far(x);
        }
        x - T::two_pi()
    } else if x < -pi {
        if x < -three_pi {
            return wrap_far(x);
        }
        x + T::two_pi()
    } else {
        x
    }
}

/// [`wrap`] for `x` in `[-3 pi, 3 pi]` (a sum or difference of two wrapped angles), without
/// the far branch: a select each way, so that the batch kernels can run it on many lanes. Equal
/// to `wrap(x)` there.
#[inline(always)]
pub(crate) fn wrap_near<T: RealField + Copy>(x: T) -> T {
    let pi = T::pi();
    let up = if x < -pi { x + T::two_pi() } else { x };
    if x > pi { x - T::two_pi() } else { up }
}

/// How a closed form evaluates `atan2` ([`crate::elementary`]): [`Lanes`], branch-free, for
/// the batch kernels' vector loops, or [`Scalar`], its twin with the same bits that evaluates
/// only the branch an input needs. The closed forms are generic over it so that one source
/// serves both, and a scalar answer is a kernel's answer bit for bit.
pub(crate) trait Arctan {
    fn atan2<T: RealField + Copy>(y: T, x: T) -> T;
}

/// The branch-free `atan2`.
pub(crate) struct Lanes;

/// The scalar twin.
pub(crate) struct Scalar;

impl Arctan for Lanes {
    #[inline(always)]
    fn atan2<T: RealField + Copy>(y: T, x: T) -> T {
        crate::elementary::atan2_real(y, x)
    }
}

impl Arctan for Scalar {
    #[inline(always)]
    fn atan2<T: RealField + Copy>(y: T, x: T) -> T {
        crate::elementary::atan2_real_scalar(y, x)
    }
}

/// Far out (sums of many angles): reduce by whole turns, then by at most one more.
#[cold]
#[inline(never)]
fn wrap_far<T: RealField + Copy>(x: T) -> T {
    let pi = T::pi();
    let r = x - (x / T::two_pi()).round() * T::two_pi();
    if r > pi {
        r - T::two_pi()
    } else if r < -pi {
        r + T::two_pi()
    } else {
        r
    }
}

/// `a + 2 pi k` nearest `prev`.
pub fn unwrap_angle<T: RealField + Copy>(prev: T, a: T) -> T {
    let tau = T::two_pi();
    a + ((prev - a) / tau).round() * tau
}

/// Each angle of `a` unwrapped onto the value nearest the same angle of `prev`.
pub fn unwrap<T: RealField + Copy>(prev: [T; 3], a: [T; 3]) -> [T; 3] {
    core::array::from_fn(|i| unwrap_angle(prev[i], a[i]))
}
