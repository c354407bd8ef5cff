//! Serde round trips of the public result and configuration types.
#![cfg(feature = "serde")]

use dual_euler::{Convention, Davenport, DavenportSolver, EulerAngles, Tolerances};
use nalgebra::Vector3;

#[test]
fn conventions_serialize_by_name() {
    for conv in Convention::all() {
        let json = serde_json::to_string(&conv).unwrap();
        assert_eq!(json, format!("\"{}\"", conv.name()));
        assert_eq!(serde_json::from_str::<Convention>(&json).unwrap(), conv);
    }
    let err = serde_json::from_str::<Convention>("\"ZZX\"").unwrap_err();
    assert!(err.to_string().contains("not one of the 24"), "{err}");
}

#[test]
fn results_and_tolerances_round_trip() {
    let conv: Convention = "zyx".parse().unwrap();
    let r = conv.compose([0.1f64, 0.2, 0.3]);
    let e = conv.decompose(&r);
    let back: EulerAngles<f64> = serde_json::from_str(&serde_json::to_string(&e).unwrap()).unwrap();
    assert_eq!(back, e);
    let solver = DavenportSolver::new([Vector3::z(), Vector3::x(), Vector3::y()]).unwrap();
    let d = solver.decompose(&solver.compose([0.5, 0.6, 0.7]));
    let back: Davenport<f64> = serde_json::from_str(&serde_json::to_string(&d).unwrap()).unwrap();
    assert_eq!(back, d);
    let t = Tolerances::<f64>::scipy();
    let back: Tolerances<f64> = serde_json::from_str(&serde_json::to_string(&t).unwrap()).unwrap();
    assert_eq!(back, t);
}
