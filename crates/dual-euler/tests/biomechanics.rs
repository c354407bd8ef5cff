//! The knee joint coordinate system example (`examples/knee_jcs.rs`), run as a test: a
//! synthetic motion decomposed frame by frame, checked against the generating values, by
//! composing back, and against the classic Grood-Suntay formulas.
#[path = "../examples/knee_jcs.rs"]
mod knee_jcs;

#[test]
fn knee_joint_coordinate_system() {
    let r = knee_jcs::run(2001, false);
    assert_eq!(r.frames, 2001);
    assert!(r.angle_error < 1e-12, "{r:?}");
    assert!(r.slide_error < 1e-9, "{r:?}");
    assert!(r.residual < 1e-9, "{r:?}");
    assert!(r.classic_angle < 1e-12, "{r:?}");
    assert!(r.classic_slide < 1e-9, "{r:?}");
}
