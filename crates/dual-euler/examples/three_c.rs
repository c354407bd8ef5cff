//! Inverse and forward kinematics of the paper's 3C manipulator, read from its robot file
//! (`examples/paper_3c.toml`), at the paper's pose `E` of equation (8).
//!
//! ```text
//! cargo run --release --features serde --example three_c
//! ```
use dual_euler::screw::motion_residual;
use dual_euler::three_c::{Checked, RobotDescription};
use nalgebra::Matrix4;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let text = include_str!("paper_3c.toml");
    let robot = toml::from_str::<RobotDescription>(text)?.build()?;
    #[rustfmt::skip]
    let e = Matrix4::new(0.0, 0.0, -1.0, -115.0,
                         0.0, 1.0,  0.0,   25.0,
                         1.0, 0.0,  0.0,   85.0,
                         0.0, 0.0,  0.0,    1.0);
    let ik = robot.inverse_matrix(&e)?;
    let pose = dual_euler::screw::check_rigid(&e, &Default::default())?;
    println!(
        "pose E of equation (8); paper: t = {{43.16, -129.08, 67.16}}, d = {{52.49, 2.9, 89.54}}"
    );
    println!(
        "                        and  t = {{-223.16, 129.08, 112.84}}, d = {{57.51, -2.9, 40.46}}"
    );
    for c in ik.checked.iter().flatten() {
        let Checked::Accepted(j) = c else { continue };
        println!(
            "theta = {:9.4} {:9.4} {:9.4} deg   d = {:8.4} {:8.4} {:8.4}   |FK - E| = {:.1e}",
            j.angles[0].to_degrees(),
            j.angles[1].to_degrees(),
            j.angles[2].to_degrees(),
            j.slides[0],
            j.slides[1],
            j.slides[2],
            motion_residual(&robot.forward(j), &pose)
        );
    }
    Ok(())
}
