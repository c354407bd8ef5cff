//! The 3C manipulator: the paper's Section 4 example, constructed answers through forward
//! kinematics, limits, and the degenerate cases.
mod common;

use common::*;
use dual_euler::Error;
use dual_euler::Kind;
use dual_euler::generalized_dual::GeneralizedDual;
use dual_euler::three_c::{Checked, JointLimit, Joints, Link, ThreeC, Variable};
use nalgebra::{Isometry3, Matrix4, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand::rngs::StdRng;

#[rustfmt::skip]
fn paper_pose() -> Matrix4<f64> {
    Matrix4::new(
        0.0, 0.0, -1.0, -115.0,
        0.0, 1.0, 0.0, 25.0,
        1.0, 0.0, 0.0, 85.0,
        0.0, 0.0, 0.0, 1.0,
    )
}

fn paper_robot() -> ThreeC<f64> {
    let d = f64::to_radians;
    let links = [
        Link::new(d(-30.0), 35.0),
        Link::new(d(70.0), 0.0),
        Link::new(0.0, 30.0),
    ];
    ThreeC::new(links)
        .unwrap()
        .with_tool(Isometry3::translation(0.0, 0.0, 50.0))
        .unwrap()
}

/// Equation (7) written out factor by factor, independent of `ThreeC::forward`.
fn paper_chain(j: &Joints<f64>) -> Matrix4<f64> {
    let d = f64::to_radians;
    let rz = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a).to_homogeneous();
    let rx = |a: f64| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a).to_homogeneous();
    let tz = |s: f64| Translation3::new(0.0, 0.0, s).to_homogeneous();
    let tx = |s: f64| Translation3::new(s, 0.0, 0.0).to_homogeneous();
    let (t, s) = (j.angles, j.slides);
    tz(s[0])
        * rz(t[0])
        * rx(d(-30.0))
        * tx(35.0)
        * tz(s[1])
        * rz(t[1])
        * rx(d(70.0))
        * tz(s[2])
        * rz(t[2])
        * tz(50.0)
        * tx(30.0)
}

fn max_abs(m: &Matrix4<f64>) -> f64 {
    m.iter().fold(0.0, |a, x| a.max(x.abs()))
}

#[test]
fn paper_section_4() {
    let robot = paper_robot();
    let e = paper_pose();
    let ik = robot.inverse_matrix(&e).unwrap();
    assert!(matches!(ik.outcome, GeneralizedDual::Regular { .. }));
    let sols: Vec<Joints<f64>> = ik.accepted().copied().collect();
    assert_eq!(sols.len(), 2);
    // PAPER-NOTES: {43.16, -129.08, 67.16}, {52.49, 2.90, 89.54} and
    // {-223.16 = 136.84, 129.08, 112.84}, {57.51, -2.90, 40.46}.
    let expected = [
        ([43.16f64, -129.08, 67.16], [52.49, 2.90, 89.54]),
        ([136.84, 129.08, 112.84], [57.51, -2.90, 40.46]),
    ];
    for (angles, slides) in expected {
        let hit = sols.iter().any(|j| {
            (0..3).all(|i| {
                angle_distance(j.angles[i], angles[i].to_radians()) < 0.01f64.to_radians()
                    && (j.slides[i] - slides[i]).abs() < 0.01
            })
        });
        assert!(hit, "{angles:?} {slides:?} not in {sols:?}");
        // The rounded values reproduce E to about 3e-3 (PAPER-NOTES).
        let rounded = Joints {
            angles: angles.map(f64::to_radians),
            slides,
        };
        assert!(max_abs(&(paper_chain(&rounded) - e)) < 5e-3);
    }
    for j in &sols {
        assert!(max_abs(&(paper_chain(j) - e)) < 1e-12, "{j:?}");
        assert!(max_abs(&(robot.forward(j).to_homogeneous() - e)) < 1e-12);
    }
}

fn random_pose(rng: &mut StdRng, radius: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(random_unit(rng) * rng.random_range(0.0..radius)),
        random_quaternion(rng),
    )
}

/// A random link with `|sin alpha| > 0.1`.
fn random_link(rng: &mut StdRng) -> Link<f64> {
    loop {
        let alpha = random_angle(rng);
        if alpha.sin().abs() > 0.1 {
            return Link::new(alpha, rng.random_range(-10.0..10.0));
        }
    }
}

fn random_joints(rng: &mut StdRng) -> Joints<f64> {
    Joints {
        angles: [0; 3].map(|_| random_angle(rng)),
        slides: [0; 3].map(|_| rng.random_range(-10.0..10.0)),
    }
}

fn pose_residual(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    max_abs(&(a.to_homogeneous() - b.to_homogeneous()))
}

#[test]
fn constructed_robots_and_joints() {
    let mut rng = rng(41);
    let mut worst: f64 = 0.0;
    let mut unresolved_cases = 0;
    for case in 0..20_000 {
        let links = [0; 3].map(|_| random_link(&mut rng));
        let robot = ThreeC::new(links)
            .unwrap()
            .with_base(random_pose(&mut rng, 10.0))
            .unwrap()
            .with_tool(random_pose(&mut rng, 10.0))
            .unwrap()
            .with_offsets(random_joints(&mut rng))
            .unwrap();
        let known = random_joints(&mut rng);
        let pose = robot.forward(&known);
        let ik = robot.inverse(&pose);
        let GeneralizedDual::Regular { .. } = ik.outcome else {
            panic!("case {case}: {:?}", ik.outcome);
        };
        let sols: Vec<_> = ik.accepted().copied().collect();
        assert_eq!(sols.len(), 2);
        for j in &sols {
            let res = pose_residual(&robot.forward(j), &pose);
            worst = worst.max(res);
            assert!(res < 1e-10, "case {case}: {res:e}");
        }
        // The known answer, up to the conditioning of the pose at it (next to a double root
        // the slides are determined only to about eps / separation^2, along one direction):
        // every direction the pose resolves to better than 1e-3 is checked, with bounds that
        // stay small (see `conditioned_match`).
        let found = sols
            .iter()
            .map(|j| matches_known(&robot, &pose, j, &known))
            .collect::<Vec<_>>();
        let Some(unresolved) = found.iter().filter_map(|r| r.as_ref().ok()).min() else {
            panic!("case {case}: {known:?} not in {sols:?}: {found:?}");
        };
        assert!(*unresolved <= 1, "case {case}: {found:?}");
        unresolved_cases += usize::from(*unresolved > 0);
    }
    println!("largest residual {worst:e}, {unresolved_cases} cases with an unresolved direction");
}

/// The joint axes of `robot` at `j` in the pose's frame: the z axis of each joint frame
/// (direction, and the joint frame's origin on it).
fn joint_axes(robot: &ThreeC<f64>, j: &Joints<f64>) -> [(Vector3<f64>, Vector3<f64>); 3] {
    robot
        .frames(j)
        .joints
        .map(|f| (f.rotation * Vector3::z(), f.translation.vector))
}

/// Whether the joint values `x` are the generating ones `known` up to the conditioning of the
/// pose (`conditioned_match`); the number of slide directions it leaves unresolved when so.
fn matches_known(
    robot: &ThreeC<f64>,
    pose: &Isometry3<f64>,
    x: &Joints<f64>,
    known: &Joints<f64>,
) -> Result<usize, String> {
    let (at_known, at_x) = (joint_axes(robot, known), joint_axes(robot, x));
    let target = pose.to_homogeneous();
    let composed = robot.forward(x).to_homogeneous();
    let t = pose.translation.vector;
    let lever = at_known
        .iter()
        .chain(&at_x)
        .fold(0.0f64, |m, (_, q)| m.max((t - q).norm()));
    let lengths = robot.links().iter().fold(
        t.amax()
            + robot.base().translation.vector.amax()
            + robot.tool().translation.vector.amax()
            + robot
                .offsets()
                .slides
                .iter()
                .fold(0.0f64, |m, d| m.max(d.abs())),
        |m, l| m + l.a.abs(),
    ) + known.slides.iter().fold(0.0f64, |m, d| m.max(d.abs()));
    let slack = Slack {
        rotation: twist_error(&target, &composed).fixed_rows::<3>(0).norm() + 1e-14,
        translation: (target - composed).fixed_view::<3, 1>(0, 3).norm() + 1e-14 * (1.0 + lengths),
        lever: 1.0 + lever,
    };
    let wrap = |a: f64| {
        (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    };
    let da = Vector3::from_fn(|i, _| wrap(x.angles[i] - known.angles[i]));
    let dd = Vector3::from_fn(|i, _| x.slides[i] - known.slides[i]);
    conditioned_match(
        &at_known.map(|(w, _)| w),
        &at_x.map(|(w, _)| w),
        &da,
        &dd,
        &slack,
    )
}

#[test]
fn limits_drop_solutions_and_say_why() {
    let d = f64::to_radians;
    let limits = [
        // theta_1 of the two solutions: 43.16 and 136.84 degrees.
        JointLimit {
            angle: Some([d(0.0), d(90.0)]),
            slide: None,
        },
        JointLimit::default(),
        JointLimit {
            angle: None,
            slide: Some([0.0, 100.0]),
        },
    ];
    let robot = paper_robot().with_limits(limits).unwrap();
    let ik = robot.inverse_matrix(&paper_pose()).unwrap();
    let accepted: Vec<_> = ik.accepted().collect();
    assert_eq!(accepted.len(), 1);
    assert!((accepted[0].angles[0].to_degrees() - 43.16).abs() < 0.01);
    let dropped: Vec<_> = ik
        .checked
        .iter()
        .filter_map(|c| match c {
            Some(Checked::Dropped { violation, .. }) => Some(*violation),
            _ => None,
        })
        .collect();
    assert_eq!(dropped.len(), 1);
    assert_eq!(dropped[0].joint, 0);
    assert_eq!(dropped[0].variable, Variable::Angle);
    assert!((dropped[0].value.to_degrees() - 136.84).abs() < 0.01);
    assert!(dropped[0].to_string().starts_with("theta1 = "));

    // A slide limit, and an angle range beyond pi that takes theta + 2 pi.
    let limits = [
        JointLimit {
            angle: Some([d(130.0), d(410.0)]),
            slide: None,
        },
        JointLimit::default(),
        JointLimit {
            angle: None,
            slide: Some([50.0, 100.0]),
        },
    ];
    let robot = paper_robot().with_limits(limits).unwrap();
    let ik = robot.inverse_matrix(&paper_pose()).unwrap();
    let accepted: Vec<_> = ik.accepted().collect();
    assert_eq!(accepted.len(), 1);
    assert!((accepted[0].angles[0].to_degrees() - (43.16 + 360.0)).abs() < 0.01);
    let reason = ik.checked.iter().find_map(|c| match c {
        Some(Checked::Dropped { violation, .. }) => Some(*violation),
        _ => None,
    });
    let reason = reason.unwrap();
    assert_eq!((reason.joint, reason.variable), (2, Variable::Slide));
    assert!((reason.value - 40.46).abs() < 0.01);

    let bad = [
        JointLimit {
            angle: None,
            slide: Some([1.0, 0.0]),
        },
        JointLimit::default(),
        JointLimit::default(),
    ];
    assert!(matches!(
        paper_robot().with_limits(bad),
        Err(Error::BadLimit { .. })
    ));
}

#[test]
fn gimbal_lock_of_the_orientation() {
    // alpha_2 = -alpha_1 and theta_2 = 0 make joint axes 1 and 3 parallel.
    let mut rng = rng(42);
    for case in 0..500 {
        let l1 = random_link(&mut rng);
        let l2 = Link::new(-l1.alpha, rng.random_range(-10.0..10.0));
        let robot = ThreeC::new([l1, l2, random_link(&mut rng)])
            .unwrap()
            .with_tool(random_pose(&mut rng, 5.0))
            .unwrap();
        let mut known = random_joints(&mut rng);
        known.angles[1] = 0.0;
        let pose = robot.forward(&known);
        let ik = robot.inverse(&pose);
        let GeneralizedDual::GimbalLock(lock) = ik.outcome else {
            panic!("case {case}: {:?}", ik.outcome);
        };
        for set in &lock.sets {
            let j = Joints {
                angles: set.map(|s| s.angle),
                slides: set.map(|s| s.slide),
            };
            assert!(
                pose_residual(&robot.forward(&j), &pose) < 1e-10,
                "case {case}"
            );
        }
        assert_eq!(ik.accepted().count(), 2);
    }
}

#[test]
fn unreachable_orientation_returns_the_nearest() {
    // Twists of 20 and 30 degrees reach only orientations with n1 . R n3 near 1.
    let d = f64::to_radians;
    let robot = ThreeC::new([
        Link::new(d(20.0), 5.0),
        Link::new(d(30.0), 3.0),
        Link::new(d(90.0), 1.0),
    ])
    .unwrap();
    let pose = Isometry3::from_parts(
        Translation3::new(1.0, 2.0, 3.0),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), d(150.0)),
    );
    let ik = robot.inverse(&pose);
    let GeneralizedDual::Unreachable { nearest, residual } = ik.outcome else {
        panic!("{:?}", ik.outcome);
    };
    assert!(residual > 0.1);
    let j = Joints {
        angles: nearest.map(|s| s.angle),
        slides: nearest.map(|s| s.slide),
    };
    assert!((pose_residual(&robot.forward(&j), &pose) - residual).abs() < 1e-9);
    assert_eq!(ik.accepted().count(), 0);
}

#[test]
fn bad_robots_are_refused() {
    let err = ThreeC::new([
        Link::new(0.0, 1.0),
        Link::new(1.0, 1.0),
        Link::new(1.0, 1.0),
    ])
    .unwrap_err();
    assert!(matches!(err, Error::ParallelAxes { first: 0, .. }), "{err}");
    let err = ThreeC::new([
        Link::new(1.0, 1.0),
        Link::new(std::f64::consts::PI, 1.0),
        Link::new(1.0, 1.0),
    ])
    .unwrap_err();
    assert!(matches!(err, Error::ParallelAxes { first: 1, .. }), "{err}");
    let err = ThreeC::new([
        Link::new(1.0, 1.0),
        Link::new(1.0, f64::NAN),
        Link::new(1.0, 1.0),
    ])
    .unwrap_err();
    assert!(matches!(err, Error::NonFinite { index: 1, .. }), "{err}");
    let mut m = paper_pose();
    m[(3, 3)] = 2.0;
    assert!(matches!(
        paper_robot().inverse_matrix(&m),
        Err(Error::NotHomogeneous { .. })
    ));
}

#[test]
fn twist_matches_finite_differences_of_forward_kinematics() {
    let mut rng = rng(43);
    for case in 0..500 {
        let robot = ThreeC::new([0; 3].map(|_| random_link(&mut rng)))
            .unwrap()
            .with_base(random_pose(&mut rng, 5.0))
            .unwrap()
            .with_tool(random_pose(&mut rng, 5.0))
            .unwrap()
            .with_offsets(random_joints(&mut rng))
            .unwrap();
        let j = random_joints(&mut rng);
        let r = random_joints(&mut rng);
        let at = |h: f64| {
            robot.forward(&Joints {
                angles: [0, 1, 2].map(|i| j.angles[i] + h * r.angles[i]),
                slides: [0, 1, 2].map(|i| j.slides[i] + h * r.slides[i]),
            })
        };
        let h = 1e-6;
        let (p, m) = (at(h), at(-h));
        let d = (p.rotation * m.rotation.inverse()).scaled_axis() / (2.0 * h);
        // The velocity of the moving point that is at the origin now.
        let x0 = at(0.0).inverse() * nalgebra::Point3::origin();
        let dv = ((p * x0).coords - (m * x0).coords) / (2.0 * h);
        let (w, v) = robot.twist(&j, &r);
        assert!((w - d).amax() < 1e-6, "case {case}: {w} vs {d}");
        assert!(
            (v - dv).amax() < 1e-5 * (1.0 + v.amax()),
            "case {case}: {v} vs {dv}"
        );
        match robot.joint_rates(&j, &w, &v) {
            dual_euler::rates::JointRates::Regular(back) => {
                for (i, b) in back.iter().enumerate() {
                    assert!((b.angle - r.angles[i]).abs() < 1e-6 * (1.0 + r.angles[i].abs()));
                    assert!((b.slide - r.slides[i]).abs() < 1e-6 * (1.0 + r.slides[i].abs()));
                }
            }
            other => panic!("case {case}: {other:?}"),
        }
    }
}

/// A pose reachable by construction `6.4e-8` from the fold (`theta2` next to the coplanar
/// configuration), inside the band float64 cannot decide, was answered `unreachable` with
/// residual 3.65e-7 (the accuracy study's 3C boundary family): the rank cut of the minimum-norm
/// slides dropped the direction the pose needs. It must be answered exactly.
#[test]
fn reachable_just_off_the_fold_is_answered_exactly() {
    let robot = ThreeC::new([
        Link::new(-1.5661571184883958, -5.457330906273983),
        Link::new(2.541728102326811, 0.18985250927845243),
        Link::new(-2.282710720612541, 7.639598350714284),
    ])
    .unwrap();
    let known = Joints {
        angles: [
            -0.17218449854612716,
            3.1415925892266237,
            -0.8241714875437989,
        ],
        slides: [9.581569737648824, 8.352082907993996, 7.865360918901608],
    };
    let pose = robot.forward(&known);
    let ik = robot.inverse(&pose);
    assert!(ik.outcome.kind().is_exact(), "{:?}", ik.outcome);
    assert!(!ik.outcome.sets().is_empty());
    assert_sets_compose_back(&robot, &ik.outcome, &pose);
}

/// Every returned set, through the forward kinematics, within the bound of `pose`.
fn assert_sets_compose_back(
    robot: &ThreeC<f64>,
    outcome: &GeneralizedDual<f64>,
    pose: &Isometry3<f64>,
) {
    for s in outcome.sets() {
        let j = Joints {
            angles: s.map(|x| x.angle),
            slides: s.map(|x| x.slide),
        };
        let res = dual_euler::screw::motion_residual(&robot.forward(&j), pose);
        assert!(robot.is_exact(res, pose), "{s:?}: {res:e}");
    }
}

/// Poses of the accuracy study's 3C boundary family, reachable by construction `1.1e-8..3.2e-8`
/// from the fold, answered `unreachable` with residuals 1.3 to 14 times the bound: the polish
/// from the orientation's double root slid along the flat valley (to `theta2 = -5.6e-5` in the
/// first), while the pose's two roots sit `5e-8..1e-7` either side of it. Each must be answered
/// by sets that compose back within the bound: both roots found (`Regular`) for the first and
/// third; for the second and fourth one root (`Single`, whose `other` is where the search for
/// the second stopped).
/// `(alpha, a)` of three links.
type Links = [[f64; 2]; 3];
/// The first three rows of a pose.
type Rows = [[f64; 4]; 3];

#[test]
fn two_roots_just_off_the_fold_are_found() {
    #[rustfmt::skip]
    let kinds = [Kind::Regular, Kind::Single, Kind::Regular, Kind::Single];
    let cases: [(Links, Rows); 4] = [
        (
            [
                [-1.220419978649326, 3.7839348169096336],
                [-2.838511144695746, -0.05534384477886434],
                [-1.9904797188913477, -2.8228739173583683],
            ],
            [
                [
                    0.7142155479262066,
                    -0.6757191456036042,
                    -0.18248229329226312,
                    -1.3032157334301564,
                ],
                [
                    0.49589919755677175,
                    0.6725127539372935,
                    -0.5493728985436278,
                    2.479314033322346,
                ],
                [
                    0.4939434552284485,
                    0.3018778429371927,
                    0.815407647119261,
                    4.703350033840624,
                ],
            ],
        ),
        (
            [
                [-2.8708835408408735, -9.809262343076796],
                [1.9594270496627377, -2.33690528267251],
                [2.8634462996582046, -6.833455817724284],
            ],
            [
                [
                    -0.5252564210593688,
                    0.8269556710736611,
                    0.2006240519354895,
                    -8.507801978961824,
                ],
                [
                    0.5356521806490062,
                    0.5045120828091925,
                    -0.6771589914233547,
                    -2.263589157343877,
                ],
                [
                    -0.6611977264796571,
                    -0.2482173974133186,
                    -0.7079588195082333,
                    5.546771298816998,
                ],
            ],
        ),
        (
            [
                [0.33310788556178617, -3.942092231960352],
                [1.2131969224604378, 4.661327157791714],
                [-0.4409005137844262, 7.676971114690346],
            ],
            [
                [
                    0.6188742078208895,
                    -0.18196982707471984,
                    0.7641215197391467,
                    10.543665508200654,
                ],
                [
                    -0.3175418464534601,
                    0.8318031533048222,
                    0.4552699088486757,
                    6.616765237472501,
                ],
                [
                    -0.7184440762126121,
                    -0.5243953624762054,
                    0.45699848267631643,
                    2.7221063397858587,
                ],
            ],
        ),
        (
            [
                [-2.283591311421479, -9.431443738510115],
                [-1.2423268949974022, -7.577447719289189],
                [0.08912116564034411, -8.252843274264407],
            ],
            [
                [
                    -0.8421986707988254,
                    -0.3597717652802737,
                    0.4015789782991728,
                    9.871757117253289,
                ],
                [
                    -0.39675895724250815,
                    0.9178707739339635,
                    -0.00977610381002186,
                    -13.485414615666787,
                ],
                [
                    -0.3650804414817773,
                    -0.16756347831488336,
                    -0.915772216210171,
                    4.8747152407376335,
                ],
            ],
        ),
    ];
    for ((links, rows), kind) in cases.into_iter().zip(kinds) {
        let robot = ThreeC::new(links.map(|l| Link::new(l[0], l[1]))).unwrap();
        let m = Matrix4::from_fn(|i, j| {
            if i < 3 {
                rows[i][j]
            } else if j < 3 {
                0.0
            } else {
                1.0
            }
        });
        let ik = robot.inverse_matrix(&m).unwrap();
        assert_eq!(ik.outcome.kind(), kind, "{:?}", ik.outcome);
        let target: Isometry3<f64> = nalgebra::try_convert(m).unwrap();
        assert_sets_compose_back(&robot, &ik.outcome, &target);
    }
}
