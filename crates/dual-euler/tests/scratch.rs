mod common;
use common::*;
use dual_euler::DavenportSolver;

#[test]
fn scratch() {
    let mut g = rng(1);
    let mut rows = vec![];
    for _ in 0..100000 {
        let axes = random_axes(&mut g, 0.05);
        let s = DavenportSolver::new(axes).unwrap();
        let known = [random_angle(&mut g), random_angle(&mut g), random_angle(&mut g)];
        let r = s.compose(known);
        let d = s.decompose(&r);
        let mut worst = 0.0f64;
        for set in d.sets() { worst = worst.max(residual(&s.compose(*set), &r)); }
        rows.push((worst, known, d, axes));
    }
    rows.sort_by(|a,b| b.0.partial_cmp(&a.0).unwrap());
    for r in &rows[..3] {
        println!("{:e} known {:?}", r.0, r.1);
        let s = DavenportSolver::new(r.3).unwrap();
        let rr = s.compose(r.1);
        for set in r.2.sets() {
            println!("  set {:?} res {:e}", set, residual(&s.compose(*set), &rr));
            // perturb each angle
            for k in 0..3 { for h in [-1e-13, 1e-13, -1e-12, 1e-12] { let mut p = *set; p[k] += h; print!(" {:.1e}", residual(&s.compose(p), &rr)); } println!(); }
        }
    }
}
