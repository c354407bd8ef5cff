use dual_euler::screw::motion_residual;
use dual_euler::three_c::{Link, ThreeC};
use nalgebra::Isometry3;
fn main() {
    let robot = ThreeC::new([
        Link::new(0.1f32, 1.0),
        Link::new(0.2, 1.0),
        Link::new(0.3, 1.0),
    ])
    .unwrap();
    let pose = Isometry3::identity();
    let ik = robot.inverse(&pose);
    println!("{:?} scale {:e}", ik.outcome, robot.scale(&pose));
    for j in ik.accepted() {
        println!("res {:e}", motion_residual(&robot.forward(j), &pose));
    }
    let r64 = ThreeC::new([
        Link::new(0.1f64, 1.0),
        Link::new(0.2, 1.0),
        Link::new(0.3, 1.0),
    ])
    .unwrap();
    for j in ik.accepted() {
        let j64 = dual_euler::three_c::Joints {
            angles: j.angles.map(|x| x as f64),
            slides: j.slides.map(|x| x as f64),
        };
        println!(
            "res in f64 {:e}",
            motion_residual(&r64.forward(&j64), &Isometry3::identity())
        );
    }
}
