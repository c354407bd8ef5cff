//! Inverse kinematics of an oblique spherical wrist: three revolute axes through one point that
//! are not mutually orthogonal (paper, Section 4: "calculating the inverse kinematics of an
//! oblique spherical wrist is equivalent to solving (1)"). The wrist's orientation is
//! `R = R_n1(q1) R_n2(q2) R_n3(q3)` with the axes at the zero configuration, so the joint angles
//! are the generalized Euler angles of the target orientation about those axes.
//!
//! ```text
//! cargo run --release --example oblique_wrist
//! ```
use dual_euler::{Davenport, DavenportSolver, rotation::residual};
use nalgebra::{Rotation3, Unit, Vector3};

fn main() -> Result<(), dual_euler::Error> {
    let d = f64::to_radians;
    // A wrist with 60 degrees between consecutive axes, expressed at the zero configuration in
    // the forearm frame; n3 is n1 turned 120 degrees about n2.
    let n1 = Vector3::z();
    let n2 = Vector3::new(0.0, d(60.0).sin(), d(60.0).cos());
    let n3 = Rotation3::from_axis_angle(&Unit::new_normalize(n2), d(120.0)) * n1;
    let wrist = DavenportSolver::new([n1, n2, n3])?;
    // The middle angle that puts the three joint axes in one plane: the workspace boundary.
    let m = n1.cross(&n2);
    let boundary = (-m.dot(&n3)).atan2(m.dot(&n2.cross(&n3)));

    let targets = [
        (
            "reachable",
            Rotation3::from_euler_angles(d(20.0), d(-35.0), d(50.0)),
        ),
        // Reachable iff n1 . R n3 lies in [c2 c3 - s2 s3, c2 c3 + s2 s3] = [-0.5, 1].
        (
            "out of reach",
            Rotation3::rotation_between(&n3, &-n1).unwrap_or_default(),
        ),
        (
            "at the boundary",
            wrist.compose([d(10.0), boundary, d(-25.0)]),
        ),
        // q2 = -120 degrees turns n3 back onto n1: joint axes 1 and 3 line up.
        ("gimbal lock", wrist.compose([d(10.0), d(-120.0), d(-25.0)])),
    ];
    for (name, r) in targets {
        println!("{name}:");
        match wrist.decompose(&r) {
            Davenport::Regular { sets } => {
                for s in sets {
                    println!(
                        "  q = {:8.3} {:8.3} {:8.3} deg, residual {:.1e}",
                        s[0].to_degrees(),
                        s[1].to_degrees(),
                        s[2].to_degrees(),
                        residual(wrist.compose(s).matrix(), r.matrix())
                    );
                }
            }
            Davenport::DoubleRoot { set } => println!(
                "  double root q = {:.3?} deg, residual {:.1e}",
                set.map(f64::to_degrees),
                residual(wrist.compose(set).matrix(), r.matrix())
            ),
            Davenport::GimbalLock(lock) => println!(
                "  gimbal lock: q1 {} q3 = {:.3} deg is fixed, q2 = {:.3} deg; representative residual {:.1e}",
                match lock.combination {
                    dual_euler::Combination::Sum => "+",
                    dual_euler::Combination::Difference => "-",
                },
                lock.value.to_degrees(),
                lock.representative[1].to_degrees(),
                residual(wrist.compose(lock.representative).matrix(), r.matrix())
            ),
            Davenport::Unreachable { nearest, residual } => println!(
                "  unreachable: nearest q = {:.3?} deg, residual {residual:.3}",
                nearest.map(f64::to_degrees)
            ),
        }
    }
    Ok(())
}
