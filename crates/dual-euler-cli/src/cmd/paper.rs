//! `dual-euler paper`: both worked examples of the paper, each solution next to the paper's
//! printed values (degrees), with its composition residual.

use dual_euler::DavenportSolver;
use dual_euler::rotation::residual;
use dual_euler::screw::{check_rigid, motion_residual};
use dual_euler::three_c::RobotDescription;
use dual_euler_cli::units::{angle_in, angle_out};
use nalgebra::{Matrix4, Rotation3, Unit, Vector3};

// The library crate's `examples/paper_3c.toml`, through a link that `cargo package` resolves.
const ROBOT: &str = include_str!("../../paper_3c.toml");

pub fn run() -> Result<(), Box<dyn std::error::Error>> {
    let d = |x: f64| angle_in(x, true);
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
    println!("Section 2: R = R_n(60 deg) = R_n1(a1) R_n2(a2) R_n3(a3)");
    println!("  n1 = (cos80 cos45, cos80 sin45, sin80), n2 = (sin60, cos60, 0), n3 = (1, 0, 0)");
    println!("  n  = (cos50 cos25, cos50 sin25, sin50)");
    let solver = DavenportSolver::new([n1, n2, n3])?;
    let result = solver.decompose(&r);
    let kind = result.kind();
    println!("  kind: {kind}");
    // The paper prints each set in the reverse order of equation (1) (PAPER-NOTES.md).
    let printed = [[48.63, -4.50, 33.73], [-12.21, 179.27, -139.79]];
    println!(
        "  {:<4} {:>30}   {:>26}   {:>9}",
        "set", "a1, a2, a3 (deg)", "paper (reversed back)", "residual"
    );
    for (k, set) in result.sets().iter().enumerate() {
        let g = set.map(|x| angle_out(x, true));
        let p = printed[k];
        let res = residual(solver.compose(*set).matrix(), r.matrix());
        println!(
            "  {:<4} {:>10.4}{:>10.4}{:>10.4}   {:>8.2} {:>8.2} {:>8.2}   {:>9.1e}",
            k + 1,
            g[0],
            g[1],
            g[2],
            p[0],
            p[1],
            p[2],
            res
        );
    }

    println!();
    println!("Section 4: the 3C robot of equation (7) at the pose E of equation (8)");
    let robot = toml::from_str::<RobotDescription>(ROBOT)?.build()?;
    #[rustfmt::skip]
    let e = Matrix4::new(0.0, 0.0, -1.0, -115.0,
                         0.0, 1.0,  0.0,   25.0,
                         1.0, 0.0,  0.0,   85.0,
                         0.0, 0.0,  0.0,    1.0);
    println!("  E = [[0, 0, -1, -115], [0, 1, 0, 25], [1, 0, 0, 85], [0, 0, 0, 1]]");
    let ik = robot.inverse_matrix(&e)?;
    let pose = check_rigid(&e, &Default::default())?;
    let kind = ik.outcome.kind();
    println!("  kind: {kind}");
    // Paper: {43.16, -129.08, 67.16}, {52.49, 2.9, 89.54} and {-223.16, 129.08, 112.84},
    // {57.51, -2.9, 40.46}; -223.16 is 136.84.
    let printed = [
        ([43.16, -129.08, 67.16], [52.49, 2.90, 89.54]),
        ([136.84, 129.08, 112.84], [57.51, -2.90, 40.46]),
    ];
    println!(
        "  {:<4} {:>30}   {:>30}   {:>9}",
        "sol", "theta1..3 (deg), paper below", "d1..3, paper below", "|FK - E|"
    );
    let mut sols: Vec<_> = ik.accepted().copied().collect();
    sols.sort_by(|a, b| a.angles[0].total_cmp(&b.angles[0]));
    for (k, j) in sols.iter().enumerate() {
        let (pa, pd) = printed[k.min(1)];
        let res = motion_residual(&robot.forward(j), &pose);
        let t = j.angles.map(|x| angle_out(x, true));
        println!(
            "  {:<4} {:>10.4}{:>10.4}{:>10.4}   {:>10.4}{:>10.4}{:>10.4}   {:>9.1e}",
            k + 1,
            t[0],
            t[1],
            t[2],
            j.slides[0],
            j.slides[1],
            j.slides[2],
            res
        );
        println!(
            "  {:<4} {:>10.2}{:>10.2}{:>10.2}   {:>10.2}{:>10.2}{:>10.2}",
            "", pa[0], pa[1], pa[2], pd[0], pd[1], pd[2]
        );
    }
    Ok(())
}
