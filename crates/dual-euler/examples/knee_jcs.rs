//! Knee joint angles and translations in the joint coordinate system of Grood and Suntay (1983,
//! "A joint coordinate system for the clinical description of three-dimensional motions:
//! application to the knee", J. Biomech. Eng. 105), as a generalized dual Euler decomposition.
//!
//! The JCS has three axes: `e1` fixed in the femur (flexion-extension, medio-lateral), `e3`
//! fixed in the tibia (internal-external rotation, the long axis) and the floating axis
//! `e2 = e3 x e1 / |e3 x e1|` (ab-adduction). Translations are measured along the same three
//! axes. In the neutral pose the anatomical axes are not quite perpendicular (here the tibia's
//! long axis leans 3 degrees), which is why the decomposition is about three arbitrary lines
//! and not a Cardan sequence.
//!
//! Written as screws, the tibia's pose in the femur frame is
//! `P = S_L1(a1, d1) S_L2(a2, d2) S_L3(a3, d3) P_ref`: `L1` is `e1` through the femur origin,
//! `L3` the tibia's axis at the neutral pose, `L2` their common perpendicular (direction
//! `n3 x n1`). Since `n2` is perpendicular to `n1` and to `n3`, the moved second axis `R1 n2` is
//! perpendicular to `e1 = n1` and to the moved tibia axis `R1 R2 n3`: it is the floating axis in
//! every frame. `a1` is flexion, `a2` adduction, `a3` internal rotation, and `d1`, `d2`, `d3`
//! the medio-lateral shift, anterior drawer and distraction relative to the neutral pose.
//!
//! The example generates a synthetic gait-like motion of both segments in the lab from known
//! joint values, recovers the values from the two segment poses per frame, and checks them three
//! ways: against the generating values, by composing back, and against the classic JCS formulas
//! (angles from `atan2` of the three axes, translations from the non-orthogonal components of
//! the origin-to-origin vector), computed here independently of the library.
//!
//! Run: `cargo run --release --example knee_jcs`.

use dual_euler::GeneralizedDualSolver;
use dual_euler::continuity::follow_dual;
use dual_euler::screw::{Line, Screw, motion_residual};
use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use std::f64::consts::PI;

/// The synthetic joint values at time `t` in `[0, 1]` (one gait cycle): flexion, adduction,
/// internal rotation (radians), then medio-lateral shift, anterior drawer, distraction (mm).
fn truth(t: f64) -> [Screw<f64>; 3] {
    let d = f64::to_radians;
    let w = 2.0 * PI * t;
    [
        Screw::new(d(5.0) + d(55.0) * (1.0 - w.cos()) / 2.0, 1.5 * w.sin()),
        Screw::new(d(3.0) * w.sin(), 4.0 * (1.0 - w.cos()) / 2.0),
        Screw::new(d(8.0) * (w + 0.5).sin(), -(1.0 - w.cos()) / 2.0),
    ]
}

/// A smooth motion of the femur in the lab (walking forward, the thigh swinging).
fn femur_in_lab(t: f64) -> Isometry3<f64> {
    let w = 2.0 * PI * t;
    Isometry3::from_parts(
        Translation3::new(1200.0 * t, 20.0 * w.sin(), 900.0 + 15.0 * (2.0 * w).cos()),
        UnitQuaternion::from_euler_angles(0.05 * w.cos(), 0.4 * w.sin(), 0.1),
    )
}

/// The outcome of one run: the largest errors over every frame.
#[derive(Debug)]
pub struct Report {
    /// Frames decomposed.
    pub frames: usize,
    /// Largest angle error against the generating values (radians).
    pub angle_error: f64,
    /// Largest slide error against the generating values (mm).
    pub slide_error: f64,
    /// Largest residual of the recovered screws composed back (mm).
    pub residual: f64,
    /// Largest difference from the classic JCS formulas: angles (radians), translations (mm).
    pub classic_angle: f64,
    /// See `classic_angle`.
    pub classic_slide: f64,
}

/// Generates the motion, decomposes every frame and checks it.
pub fn run(frames: usize, print: bool) -> Report {
    // Anatomical frames at the neutral pose, in the femur frame (mm): e1 along the femur's x
    // (lateral); the tibia's long axis leans 3 degrees forward and 2 sideways, its origin 400 mm
    // below the femur's, 4 mm behind and 2 mm lateral.
    let n1 = Vector3::x();
    let n3 = Vector3::new(2f64.to_radians().tan(), 3f64.to_radians().tan(), 1.0).normalize();
    let p3 = Vector3::new(2.0, -4.0, -400.0);
    let n2 = n3.cross(&n1).normalize();
    // The common perpendicular of L1 (through 0 along n1) and L3 (through p3 along n3): its foot
    // on L1 is at s n1 with (s n1 - p3 - u n3) perpendicular to n1 and n3.
    let c = n1.dot(&n3);
    let (b1, b3) = (n1.dot(&p3), n3.dot(&p3));
    let s = (b1 - c * b3) / (1.0 - c * c);
    let lines = [
        Line::new(n1, Vector3::zeros()).expect("e1"),
        Line::new(n2, n1 * s).expect("floating axis"),
        Line::new(n3, p3).expect("tibia axis"),
    ];
    let solver = GeneralizedDualSolver::new(lines).expect("the JCS lines are not parallel");
    // The tibia frame at the neutral pose: origin p3, long axis n3 (z), x close to the femur's.
    let z = Unit::new_normalize(n3);
    let x = Unit::new_normalize(n1 - n3 * n1.dot(&n3));
    let rot = Matrix3::from_columns(&[x.into_inner(), z.cross(&x), z.into_inner()]);
    let p_ref = Isometry3::from_parts(Translation3::from(p3), UnitQuaternion::from_matrix(&rot));

    // The measurement: femur and tibia poses in the lab.
    let times: Vec<f64> = (0..frames)
        .map(|k| k as f64 / (frames - 1).max(1) as f64)
        .collect();
    let measured: Vec<(Isometry3<f64>, Isometry3<f64>)> = times
        .iter()
        .map(|&t| {
            let femur = femur_in_lab(t);
            let tibia = femur * solver.compose(truth(t)) * p_ref;
            (femur, tibia)
        })
        .collect();

    // The analysis a biomechanist would run: relative pose, motion from the neutral pose,
    // decomposition, followed from the neutral pose (all zeros).
    let mut prev = [Screw::new(0.0, 0.0); 3];
    let mut report = Report {
        frames,
        angle_error: 0.0,
        slide_error: 0.0,
        residual: 0.0,
        classic_angle: 0.0,
        classic_slide: 0.0,
    };
    if print {
        println!(
            "{:>5} {:>9} {:>9} {:>9} {:>8} {:>8} {:>8}",
            "t", "flex", "add", "int rot", "ml (mm)", "ap (mm)", "dist"
        );
    }
    for (k, (femur, tibia)) in measured.iter().enumerate() {
        let p = femur.inverse() * tibia;
        let motion = p * p_ref.inverse();
        let got = follow_dual(&solver, &motion, prev, &solver.decompose(&motion));
        prev = got;
        let want = truth(times[k]);
        for i in 0..3 {
            report.angle_error = report.angle_error.max((got[i].angle - want[i].angle).abs());
            report.slide_error = report.slide_error.max((got[i].slide - want[i].slide).abs());
        }
        report.residual = report
            .residual
            .max(motion_residual(&(solver.compose(got) * p_ref), &p));

        // The classic JCS, from the two poses alone (Grood and Suntay): axes in the lab ...
        let e1 = femur.rotation * n1;
        let e3 = tibia.rotation * (p_ref.rotation.inverse() * n3);
        let e2 = e3.cross(&e1).normalize();
        let signed = |from: &Vector3<f64>, to: &Vector3<f64>, about: &Vector3<f64>| {
            from.cross(to).dot(about).atan2(from.dot(to))
        };
        let flexion = signed(&(femur.rotation * n2), &e2, &e1);
        let moved_n3 = UnitQuaternion::from_axis_angle(&Unit::new_normalize(e1), flexion)
            * (femur.rotation * n3);
        let adduction = signed(&moved_n3, &e3, &e2);
        let tibia_n2 = tibia.rotation * (p_ref.rotation.inverse() * n2);
        let rotation = signed(&e2, &tibia_n2, &e3);
        // ... and translations: the femur-to-tibia origin vector in the non-orthogonal basis
        // (e1, e2, e3), relative to its value at the neutral pose.
        let h = tibia.translation.vector - femur.translation.vector;
        let q = Matrix3::from_columns(&[e1, e2, e3])
            .lu()
            .solve(&h)
            .expect("the JCS axes are independent");
        let h_ref = p_ref.translation.vector;
        let q_ref = Matrix3::from_columns(&[n1, n2, n3])
            .lu()
            .solve(&h_ref)
            .expect("independent");
        let classic = [flexion, adduction, rotation];
        for i in 0..3 {
            let da = (got[i].angle - classic[i]).abs();
            report.classic_angle = report.classic_angle.max(da);
            let dq = (got[i].slide - (q[i] - q_ref[i])).abs();
            report.classic_slide = report.classic_slide.max(dq);
        }
        if print && k % (frames / 10).max(1) == 0 {
            println!(
                "{:>5.2} {:>9.3} {:>9.3} {:>9.3} {:>8.3} {:>8.3} {:>8.3}",
                times[k],
                got[0].angle.to_degrees(),
                got[1].angle.to_degrees(),
                got[2].angle.to_degrees(),
                got[0].slide,
                got[1].slide,
                got[2].slide,
            );
        }
    }
    report
}

#[allow(dead_code)]
fn main() {
    let r = run(1001, true);
    println!("{r:#?}");
    assert!(
        r.angle_error < 1e-12 && r.slide_error < 1e-9,
        "against the truth: {r:?}"
    );
    assert!(r.residual < 1e-9, "composed back: {r:?}");
    assert!(
        r.classic_angle < 1e-12 && r.classic_slide < 1e-9,
        "against the classic JCS: {r:?}"
    );
    println!("every check passed");
}
