mod common;
use common::*;
use dual_euler::{Davenport, DavenportSolver, Convention};

#[test]
fn scratch() {
    let mut g = rng(1);
    let mut worst = 0.0f64;
    let mut missing = 0;
    let mut kinds = [0usize; 4];
    for _ in 0..20000 {
        let axes = random_axes(&mut g, 0.05);
        let s = DavenportSolver::new(axes).unwrap();
        let known = [random_angle(&mut g), random_angle(&mut g), random_angle(&mut g)];
        let r = s.compose(known);
        let d = s.decompose(&r);
        match d { Davenport::Regular{..} => kinds[0]+=1, Davenport::DoubleRoot{..} => kinds[1]+=1, Davenport::GimbalLock(_) => kinds[2]+=1, Davenport::Unreachable{..} => kinds[3]+=1 }
        let mut found = false;
        for set in d.sets() {
            worst = worst.max(residual(&s.compose(*set), &r));
            if set_distance(set, &known) < 1e-6 { found = true; }
        }
        if !found { missing += 1; if missing < 3 { println!("{known:?} {d:?}"); } }
    }
    println!("kinds {kinds:?} worst {worst:e} missing {missing}");
    let mut worst = 0.0f64;
    for conv in Convention::all() {
        for _ in 0..2000 {
            let r = random_rotation(&mut g);
            let e = conv.decompose(&r);
            let e2 = conv.decompose_quaternion(&nalgebra::UnitQuaternion::from_rotation_matrix(&r));
            worst = worst.max(residual(&conv.compose(e.primary()), &r));
            worst = worst.max(residual(&conv.compose(e.alternate().unwrap()), &r));
            worst = worst.max(residual(&conv.compose(e2.primary()), &r));
            let d = set_distance(&e.primary(), &e2.primary());
            if d > 1e-9 { println!("{conv} {:?} {:?}", e, e2); break; }
        }
    }
    println!("euler worst {worst:e}");
}
