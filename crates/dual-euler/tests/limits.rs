//! Joint limits honoured by everything that leaves the library (issue 14, item 1): accepted
//! angles in the user's range, families intersected with the limits, trajectory following
//! within the limits, reasons in the robot's units. Every case is built from known joints and
//! every accepted answer is composed back.

use dual_euler::continuity::follow_three_c;
use dual_euler::screw::motion_residual;
use dual_euler::three_c::{Checked, JointLimit, Joints, Link, RobotDescription, ThreeC};
use dual_euler::{Kind, batch};
use nalgebra::Isometry3;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn paper_robot() -> ThreeC<f64> {
    ThreeC::new([
        Link::new(deg(-30.0), 35.0),
        Link::new(deg(70.0), 0.0),
        Link::new(0.0, 30.0),
    ])
    .unwrap()
    .with_tool(Isometry3::translation(0.0, 0.0, 50.0))
    .unwrap()
}

/// The paper's robot as a file describes it: degrees, the tool `T_z(50)`, no limits.
fn paper_description() -> RobotDescription {
    RobotDescription {
        degrees: true,
        links: [
            Link::new(-30.0, 35.0),
            Link::new(70.0, 0.0),
            Link::new(0.0, 30.0),
        ],
        base: None,
        tool: Some([
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 50.0],
            [0.0, 0.0, 0.0, 1.0],
        ]),
        offsets: None,
        limits: None,
    }
}

fn theta1_limit(r: [f64; 2]) -> [JointLimit<f64>; 3] {
    [
        JointLimit {
            angle: Some(r.map(deg)),
            slide: None,
        },
        JointLimit::default(),
        JointLimit::default(),
    ]
}

/// The accepted joints compose back to the pose and sit inside every limit as reported.
fn assert_accepted_ok(robot: &ThreeC<f64>, pose: &Isometry3<f64>, j: &Joints<f64>) {
    assert!(robot.within_limits(j), "{j:?} outside {:?}", robot.limits());
    let res = motion_residual(&robot.forward(j), pose);
    assert!(robot.is_exact(res, pose), "{j:?}: residual {res:e}");
}

#[test]
fn accepted_angles_are_reported_in_the_joint_range() {
    let known = Joints {
        angles: [deg(43.16), deg(-75.0), deg(120.0)],
        slides: [10.0, 20.0, 30.0],
    };
    let free = paper_robot();
    let pose = free.forward(&known);
    let ik = free.inverse(&pose);
    assert_eq!(ik.outcome.kind(), Kind::Regular, "{ik:?}");
    let theta1 = ik
        .outcome
        .sets()
        .iter()
        .map(|s| s[0].angle)
        .collect::<Vec<_>>();
    for (range, expected) in [
        ([130.0, 410.0], vec![43.16 + 360.0]),
        ([-400.0, -300.0], vec![43.16 - 360.0]),
    ] {
        let robot = paper_robot().with_limits(theta1_limit(range)).unwrap();
        let ik = robot.inverse(&pose);
        let accepted: Vec<_> = ik.accepted().copied().collect();
        assert!(!accepted.is_empty(), "{range:?}: {ik:?}");
        for j in &accepted {
            assert_accepted_ok(&robot, &pose, j);
            let d = j.angles[0].to_degrees();
            assert!(range[0] <= d && d <= range[1], "{range:?}: {d}");
        }
        // The generating solution, moved into the range.
        assert!(
            accepted.iter().any(|j| expected
                .iter()
                .any(|e| (j.angles[0].to_degrees() - e).abs() < 1e-9)),
            "{range:?}: {accepted:?}"
        );
        // What leaves through the outcome and the batch path carries the same values.
        let out = ik.outcome_in_range();
        for (k, set) in out.sets().iter().enumerate() {
            if let Some(Checked::Accepted(j)) = ik.checked[k] {
                assert_eq!(set[0].angle, j.angles[0]);
            }
        }
        let h = pose.to_homogeneous();
        let flat: [f64; 16] = core::array::from_fn(|k| h[(k / 4, k % 4)]);
        let (mut a, mut s) = ([[[0.0; 3]; 2]; 1], [[[0.0; 3]; 2]; 1]);
        let (mut kinds, mut res) = ([Kind::Regular; 1], [0.0; 1]);
        batch::three_c_inverse(&robot, &[flat], &mut a, &mut s, &mut kinds, &mut res).unwrap();
        assert!(
            a[0].iter()
                .any(|x| (x[0] - accepted[0].angles[0]).abs() < 1e-12),
            "batch {:?} vs {accepted:?}",
            a[0]
        );
    }
    // Both roots inside a range that holds them only after 2 pi.
    let robot = paper_robot()
        .with_limits(theta1_limit([200.0, 420.0]))
        .unwrap();
    let ik = robot.inverse(&pose);
    for (k, t) in theta1.iter().enumerate() {
        let Some(Checked::Accepted(j)) = ik.checked[k] else {
            panic!("{t}: {ik:?}")
        };
        assert_accepted_ok(&robot, &pose, &j);
        assert!((j.angles[0] - (t + std::f64::consts::TAU)).abs() < 1e-12);
    }
}

#[test]
fn a_lock_family_is_clipped_to_a_slide_limit_it_can_satisfy() {
    let robot = || {
        ThreeC::new([
            Link::new(deg(20.0), 0.0),
            Link::new(deg(20.0), 20.0),
            Link::new(deg(60.0), 0.0),
        ])
        .unwrap()
    };
    let known = Joints {
        angles: [deg(120.0), deg(180.0), deg(140.0)],
        slides: [0.5, -10.0, -20.5],
    };
    let pose = robot().forward(&known);
    let limits = [
        JointLimit {
            angle: None,
            slide: Some([0.0, 1.0]),
        },
        JointLimit::default(),
        JointLimit::default(),
    ];
    let limited = robot().with_limits(limits).unwrap();
    let ik = limited.inverse(&pose);
    assert_eq!(ik.outcome.kind(), Kind::GimbalLock, "{ik:?}");
    let accepted: Vec<_> = ik.accepted().copied().collect();
    assert!(!accepted.is_empty(), "the family was dropped: {ik:?}");
    for j in &accepted {
        assert_accepted_ok(&limited, &pose, j);
        assert!((0.0..=1.0).contains(&j.slides[0]), "{j:?}");
    }
    // A limit no member can meet still drops it, with the representative's reason: here d2,
    // which the family does not free.
    let limits = [
        JointLimit::default(),
        JointLimit {
            angle: None,
            slide: Some([0.0, 1.0]),
        },
        JointLimit::default(),
    ];
    let ik = robot().with_limits(limits).unwrap().inverse(&pose);
    assert_eq!(ik.accepted().count(), 0, "{ik:?}");
    // The decomposition is a lock; what leaves the library is "outside the limits".
    assert_eq!(ik.outcome.kind(), dual_euler::Kind::GimbalLock);
    assert_eq!(ik.kind(), dual_euler::Kind::OutsideLimits);
    assert_eq!(ik.kind().name(), "outside_limits");
    for c in ik.checked.iter().flatten() {
        let Checked::Dropped { violation, .. } = c else {
            panic!("{c:?}")
        };
        assert_eq!(violation.joint, 1);
    }
}

#[test]
fn following_a_trajectory_stays_within_the_limits() {
    let robot = paper_robot();
    // theta1 sweeps through 43 deg; the other root of the pose has theta1 near 137 deg.
    let frame = |k: usize| Joints {
        angles: [deg(30.0 + k as f64 * 0.5), deg(-75.0), deg(120.0)],
        slides: [10.0, 20.0, 30.0],
    };
    for (range, some) in [([0.0, 100.0], true), ([300.0, 310.0], false)] {
        let limited = paper_robot().with_limits(theta1_limit(range)).unwrap();
        let mut prev = frame(0);
        let mut answered = 0;
        for k in 0..60 {
            let pose = robot.forward(&frame(k));
            let ik = limited.inverse(&pose);
            match follow_three_c(&limited, &prev, &ik) {
                Some(j) => {
                    assert!(some, "{range:?}, frame {k}: {j:?} accepted");
                    assert_accepted_ok(&limited, &pose, &j);
                    assert!(
                        (j.angles[0] - frame(k).angles[0]).abs() < 1e-9,
                        "{k}: {j:?}"
                    );
                    prev = j;
                    answered += 1;
                }
                None => assert!(!some, "{range:?}, frame {k}: nothing within the limits"),
            }
        }
        assert_eq!(answered, if some { 60 } else { 0 });
    }
}

#[test]
fn drop_reasons_are_in_the_robots_units() {
    // A robot description with `degrees = true`, as a file would give it.
    let desc = RobotDescription {
        limits: Some([
            JointLimit {
                angle: Some([300.0, 310.0]),
                slide: None,
            },
            JointLimit::default(),
            JointLimit::default(),
        ]),
        ..paper_description()
    };
    let robot = desc.build().unwrap();
    assert!(robot.degrees());
    let known = Joints {
        angles: [deg(43.16), deg(-75.0), deg(120.0)],
        slides: [10.0, 20.0, 30.0],
    };
    let ik = robot.inverse(&robot.forward(&known));
    let reasons: Vec<String> = ik
        .checked
        .iter()
        .flatten()
        .map(|c| match c {
            Checked::Dropped { violation, .. } => violation.to_string(),
            Checked::Accepted(j) => panic!("accepted {j:?}"),
        })
        .collect();
    assert_eq!(reasons.len(), 2);
    assert!(
        reasons
            .iter()
            .any(|r| r.starts_with("theta1 = 43.16") && r.ends_with("is outside [300, 310] deg")),
        "{reasons:?}"
    );
}

#[test]
fn the_first_frame_of_a_trajectory_is_within_the_limits() {
    use dual_euler::continuity::first_three_c;
    use dual_euler::generalized_dual::GeneralizedDual;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};
    // A reachable pose with two roots: the first accepted (without limits), the one within the
    // limits, or none.
    let robot = paper_robot();
    let known = Joints {
        angles: [deg(43.0), deg(-75.0), deg(120.0)],
        slides: [10.0, 20.0, 30.0],
    };
    let pose = robot.forward(&known);
    for (range, expect) in [
        (None, None),
        (Some([0.0, 100.0]), Some(43.0)),
        (Some([300.0, 310.0]), None),
    ] {
        let limited = match range {
            Some(r) => robot.with_limits(theta1_limit(r)).unwrap(),
            None => robot,
        };
        let ik = limited.inverse(&pose);
        assert_eq!(ik.outcome.kind(), Kind::Regular, "{ik:?}");
        let first = first_three_c(&limited, &ik);
        match (first, range, expect) {
            (Some(j), _, Some(t1)) => {
                assert_accepted_ok(&limited, &pose, &j);
                assert!((j.angles[0] - deg(t1)).abs() < 1e-9, "{j:?}");
            }
            (Some(j), None, None) => assert_accepted_ok(&limited, &pose, &j),
            (None, Some(_), None) => {}
            other => panic!("{range:?}: {other:?}"),
        }
    }
    // An unreachable orientation: its nearest solution, when it is within the limits.
    let twisted = ThreeC::new([
        Link::new(deg(20.0), 5.0),
        Link::new(deg(30.0), 3.0),
        Link::new(deg(90.0), 1.0),
    ])
    .unwrap();
    let pose = Isometry3::from_parts(
        Translation3::new(1.0, 2.0, 3.0),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), deg(150.0)),
    );
    let ik = twisted.inverse(&pose);
    let GeneralizedDual::Unreachable { nearest, .. } = ik.outcome else {
        panic!("{:?}", ik.outcome);
    };
    let j = first_three_c(&twisted, &ik).expect("the nearest solution, no limits");
    for i in 0..3 {
        assert!(
            (j.slides[i] - nearest[i].slide).abs() < 1e-12,
            "{j:?} {nearest:?}"
        );
    }
    let d1 = nearest[0].slide;
    let outside = [
        JointLimit {
            angle: None,
            slide: Some([d1 + 1.0, d1 + 2.0]),
        },
        JointLimit::default(),
        JointLimit::default(),
    ];
    let limited = twisted.with_limits(outside).unwrap();
    assert_eq!(first_three_c(&limited, &limited.inverse(&pose)), None);
}

/// A followed frame's kind (`Inverse::followed_kind`, the rule of `series --robot` and Python's
/// `ThreeC.follow`): `outside_limits` for a reachable pose with nothing within the limits,
/// `unreachable` for an unreachable pose whatever the limits, the outcome's kind when a solution
/// was found.
#[test]
fn followed_kind_says_outside_limits_only_for_reachable_poses() {
    // theta1 within +-1 degree of 90: neither of the paper pose's solutions (43.16, 136.84).
    let robot = paper_robot()
        .with_limits(theta1_limit([89.0, 91.0]))
        .unwrap();
    let j = Joints {
        angles: [deg(43.16), deg(-129.08), deg(67.16)],
        slides: [52.49, 2.90, 89.54],
    };
    let pose = robot.forward(&Joints {
        angles: j.angles,
        slides: j.slides,
    });
    let ik = robot.inverse(&pose);
    assert_eq!(ik.outcome.kind(), Kind::Regular);
    assert!(ik.accepted().next().is_none());
    assert_eq!(ik.followed_kind(false), Kind::OutsideLimits);
    assert_eq!(ik.followed_kind(true), Kind::Regular);
    assert_eq!(ik.kind(), Kind::OutsideLimits);
    // Twists 0.1, 0.2, 0.3 and unit lengths cannot reach the identity (orientation first).
    let small = ThreeC::new([
        Link::new(0.1, 1.0),
        Link::new(0.2, 1.0),
        Link::new(0.3, 1.0),
    ])
    .unwrap()
    .with_limits(theta1_limit([89.0, 91.0]))
    .unwrap();
    let ik = small.inverse(&Isometry3::identity());
    assert_eq!(ik.outcome.kind(), Kind::Unreachable);
    assert_eq!(ik.followed_kind(false), Kind::Unreachable);
    assert_eq!(ik.kind(), Kind::Unreachable);
}

/// `RobotDescription::build_with` builds the described robot in `f32` and with the given
/// tolerances: the `f64` robot rounded once (forward kinematics within `f32` rounding of it),
/// the tolerances carried, and the description's degrees converted as `build` does.
#[test]
fn description_builds_in_f32_with_tolerances() {
    let description = paper_description();
    let r64 = description.build().unwrap();
    let tol = dual_euler::Tolerances::<f32> {
        gimbal_lock: 1e-4,
        ..Default::default()
    };
    let r32 = description.build_with(&tol).unwrap();
    assert_eq!(r32.tolerances().gimbal_lock, 1e-4);
    assert!(r32.degrees() && r64.degrees());
    assert!((r32.links()[1].alpha - 70f32.to_radians()).abs() < 1e-6);
    let j = |a: [f64; 3]| Joints {
        angles: a,
        slides: [52.49, 2.90, 89.54],
    };
    let a = [0.75, -2.25, 1.17];
    let p64 = r64.forward(&j(a)).to_homogeneous();
    let j32 = Joints {
        angles: a.map(|x| x as f32),
        slides: [52.49f32, 2.90, 89.54],
    };
    let p32 = r32.forward(&j32).to_homogeneous();
    for (x, y) in p64.iter().zip(p32.iter()) {
        assert!(
            (x - f64::from(*y)).abs() < 1e-4 * (1.0 + x.abs()),
            "{p64} {p32}"
        );
    }
}
