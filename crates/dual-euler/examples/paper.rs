//! The paper's Section 2 example: decompose `R_n(60 deg)` about the three given axes and print
//! both solution sets next to the paper's printed values and the composition residual.
//!
//! ```text
//! cargo run --release --example paper
//! ```
use dual_euler::{Davenport, DavenportSolver, rotation::residual};
use nalgebra::{Rotation3, Unit, Vector3};

fn main() -> Result<(), dual_euler::Error> {
    let d = |x: f64| x.to_radians();
    let n1 = Vector3::new(
        d(80.).cos() * d(45.).cos(),
        d(80.).cos() * d(45.).sin(),
        d(80.).sin(),
    );
    let n2 = Vector3::new(d(60.).sin(), d(60.).cos(), 0.0);
    let n3 = Vector3::x();
    let n = Vector3::new(
        d(50.).cos() * d(25.).cos(),
        d(50.).cos() * d(25.).sin(),
        d(50.).sin(),
    );
    let r = Rotation3::from_axis_angle(&Unit::new_normalize(n), d(60.));

    println!("Paper, Section 2: R = R_n(60 deg) = R_n1(a1) R_n2(a2) R_n3(a3)");
    println!("  n1 = (cos80 cos45, cos80 sin45, sin80), n2 = (sin60, cos60, 0), n3 = (1, 0, 0)");
    println!("  n  = (cos50 cos25, cos50 sin25, sin50)");
    let solver = DavenportSolver::new([n1, n2, n3])?;
    let result = solver.decompose(&r);
    // The paper prints each set in the reverse order of equation (1) (see PAPER-NOTES.md).
    let printed = [[33.73, -4.50, 48.63], [-139.79, 179.27, -12.21]];
    let kind = match result {
        Davenport::Regular { .. } => "regular (two sets)",
        Davenport::DoubleRoot { .. } => "double root",
        Davenport::GimbalLock(_) => "gimbal lock",
        Davenport::Unreachable { .. } => "unreachable",
    };
    println!("  solution kind: {kind}");
    println!(
        "  {:<6} {:>10} {:>10} {:>10}   {:<26} {:>9}",
        "set", "a1 (deg)", "a2 (deg)", "a3 (deg)", "paper (a3, a2, a1 printed)", "residual"
    );
    for (k, set) in result.sets().iter().enumerate() {
        let deg = set.map(f64::to_degrees);
        let res = residual(solver.compose(*set).matrix(), r.matrix());
        let p = printed[k];
        println!(
            "  {:<6} {:>10.4} {:>10.4} {:>10.4}   {:>8.2} {:>8.2} {:>8.2} {:>9.1e}",
            k + 1,
            deg[0],
            deg[1],
            deg[2],
            p[0],
            p[1],
            p[2],
            res
        );
    }
    Ok(())
}
