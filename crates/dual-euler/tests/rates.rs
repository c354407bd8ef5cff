//! Rates against finite differences of the composition, and the singular configurations.
mod common;

use common::*;
use dual_euler::davenport::compose;
use dual_euler::euler::Frame;
use dual_euler::generalized_dual::GeneralizedDualSolver;
use dual_euler::rates::{
    AngleRates, JointRates, angle_rates, angular_velocity, joint_rates, twist,
};
use dual_euler::screw::{Line, Screw};
use nalgebra::{Rotation3, Unit, Vector3};

/// vee of the skew part of `(R(t + h) - R(t - h)) R(t)^T / (2 h)`.
fn fd_omega(f: impl Fn(f64) -> Rotation3<f64>, h: f64) -> Vector3<f64> {
    let d = (f(h).matrix() - f(-h).matrix()) / (2.0 * h) * f(0.0).matrix().transpose();
    Vector3::new(
        d[(2, 1)] - d[(1, 2)],
        d[(0, 2)] - d[(2, 0)],
        d[(1, 0)] - d[(0, 1)],
    ) * 0.5
}

#[test]
fn angular_velocity_matches_finite_differences_and_inverts() {
    let mut g = rng(601);
    for case in 0..2000 {
        let axes = random_axes(&mut g, 0.1).map(Unit::new_normalize);
        let frame = if case % 2 == 0 {
            Frame::Intrinsic
        } else {
            Frame::Extrinsic
        };
        let a = [0; 3].map(|_| random_angle(&mut g));
        let rate = [0; 3].map(|_| random_angle(&mut g));
        let at = |h: f64| compose(&axes, [0, 1, 2].map(|i| a[i] + h * rate[i]), frame);
        let fd = fd_omega(at, 1e-6);
        let omega = angular_velocity(&axes, frame, a, rate, false);
        assert!((omega - fd).amax() < 1e-8, "case {case}: {omega} vs {fd}");
        let body = angular_velocity(&axes, frame, a, rate, true);
        assert!((at(0.0) * body - omega).amax() < 1e-14);
        for (w, is_body) in [(omega, false), (body, true)] {
            match angle_rates(&axes, frame, a, &w, is_body, 1.5e-8) {
                AngleRates::Regular(r) => {
                    assert!((0..3).all(|i| (r[i] - rate[i]).abs() < 1e-6 * (1.0 + rate[i].abs())));
                }
                other => panic!("case {case}: {other:?}"),
            }
        }
    }
}

#[test]
fn gimbal_lock_rates_are_singular_not_divided() {
    // ZXZ at b = 0: the first and third axes coincide; only a1' + a3' is determined.
    let axes = [Vector3::z_axis(), Vector3::x_axis(), Vector3::z_axis()];
    let omega = Vector3::new(0.3f64, -0.2, 0.7);
    let AngleRates::Singular {
        rates,
        free,
        residual,
    } = angle_rates(
        &axes,
        Frame::Intrinsic,
        [0.4, 0.0, -1.0],
        &omega,
        false,
        1.5e-8,
    )
    else {
        panic!("not singular")
    };
    // The axes at the lock span z and R_z(0.4) x: the component of omega along
    // n = (-sin 0.4, cos 0.4, 0) is what no rates produce.
    let n = Vector3::new(-0.4f64.sin(), 0.4f64.cos(), 0.0);
    assert!((residual - omega.dot(&n).abs()).abs() < 1e-12, "{residual}");
    assert!((rates[0] + rates[2] - 0.7).abs() < 1e-12);
    assert!((free[0] + free[2]).abs() < 1e-12 && free[1].abs() < 1e-12);
    let back = angular_velocity(&axes, Frame::Intrinsic, [0.4, 0.0, -1.0], rates, false);
    assert!((back - (omega - n * omega.dot(&n))).amax() < 1e-12);
}

#[test]
fn twist_matches_finite_differences_and_inverts() {
    let mut g = rng(602);
    for case in 0..1000 {
        let lines =
            random_axes(&mut g, 0.1).map(|n| Line::new(n, random_unit(&mut g) * 3.0).unwrap());
        let solver = GeneralizedDualSolver::new(lines).unwrap();
        let s = [0; 3].map(|_| Screw::new(random_angle(&mut g), random_angle(&mut g)));
        let r = [0; 3].map(|_| Screw::new(random_angle(&mut g), random_angle(&mut g)));
        let at = |h: f64| {
            solver.compose(
                [0, 1, 2]
                    .map(|i| Screw::new(s[i].angle + h * r[i].angle, s[i].slide + h * r[i].slide)),
            )
        };
        let h = 1e-6;
        let fd_w = fd_omega(|x| at(x).rotation.to_rotation_matrix(), h);
        // Velocity of the body point at the origin: d/dt of T(t) applied to T(0)^-1 (0).
        let p0 = at(0.0).inverse().translation.vector;
        let fd_v = ((at(h) * nalgebra::Point3::from(p0)).coords
            - (at(-h) * nalgebra::Point3::from(p0)).coords)
            / (2.0 * h);
        let (w, v) = twist(&solver, &s, &r);
        assert!((w - fd_w).amax() < 1e-7, "case {case}");
        assert!((v - fd_v).amax() < 1e-6, "case {case}: {v} vs {fd_v}");
        match joint_rates(&solver, &s, &w, &v, 1.5e-8) {
            JointRates::Regular(back) => {
                for i in 0..3 {
                    assert!((back[i].angle - r[i].angle).abs() < 1e-6 * (1.0 + r[i].angle.abs()));
                    assert!((back[i].slide - r[i].slide).abs() < 1e-6 * (1.0 + r[i].slide.abs()));
                }
            }
            other => panic!("case {case}: {other:?}"),
        }
    }
}

#[test]
fn coplanar_joint_axes_make_the_joint_rates_singular() {
    // Three lines through one point with coplanar directions (z, x and their sum).
    let lines = [
        Line::new(Vector3::z(), Vector3::zeros()).unwrap(),
        Line::new(Vector3::x(), Vector3::zeros()).unwrap(),
        Line::new(Vector3::new(1.0, 0.0, 1.0), Vector3::zeros()).unwrap(),
    ];
    let solver = GeneralizedDualSolver::new(lines).unwrap();
    let s = [Screw::new(0.0f64, 0.0); 3];
    let out = joint_rates(&solver, &s, &Vector3::y(), &Vector3::zeros(), 1.5e-8);
    let JointRates::Singular { residual, .. } = out else {
        panic!("{out:?}")
    };
    assert!((residual - 1.0).abs() < 1e-12, "{residual}");
}
