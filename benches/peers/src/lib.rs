//! Generalized Euler angles the way IK-Geo's spherical-wrist solver finds them: subproblem 4 for
//! the middle angle, subproblem 1 for the outer ones, on the `ik-geo` crate.
use ik_geo::solutionset::SolutionSet2;
use ik_geo::subproblems::{subproblem1, subproblem4};
use nalgebra32::{Rotation3, Unit, Vector3};

/// Both sets `[a1, a2, a3]` of `R = R_n1(a1) R_n2(a2) R_n3(a3)`, or fewer when subproblem 4
/// reports one (least-squares) root.
pub fn ik_geo_sets(n: &[Vector3<f64>; 3], r: &Rotation3<f64>) -> Vec<[f64; 3]> {
    let (n1, n2, n3) = (&n[0], &n[1], &n[2]);
    // n1 . R_n2(a2) n3 = n1 . R n3.
    let d = n1.dot(&(r * n3));
    let (roots, _ls) = subproblem4(n1, n3, n2, d);
    let roots = match roots {
        SolutionSet2::Zero => vec![],
        SolutionSet2::One(a) => vec![a],
        SolutionSet2::Two(a, b) => vec![a, b],
    };
    let rt_n1 = r.transpose() * n1;
    roots
        .into_iter()
        .map(|a2| {
            let r2 = Rotation3::from_axis_angle(&Unit::new_unchecked(*n2), a2);
            // R_n1(a1) (R_n2(a2) n3) = R n3.
            let (a1, _) = subproblem1(&(r2 * n3), &(r * n3), n1);
            // R_n3(-a3) (R_n2(-a2) n1) = R^T n1.
            let (minus_a3, _) = subproblem1(&(r2.transpose() * n1), &rt_n1, n3);
            [a1, a2, -minus_a3]
        })
        .collect()
}
