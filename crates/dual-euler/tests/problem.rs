//! The registry of problems: every entry built from its description as data, its answers
//! composing back to the input (known answers: random sets composed, then decomposed), its
//! record read by name, its follower continuous, its refusals typed.
#![cfg(feature = "serde")]

use dual_euler::outcome::Outcome;
use dual_euler::problem::{
    self, Description, Input, InputKind, RECORD, RECORD_WIDTH, Set, Solver, angles_set,
};
use dual_euler::screw::Screw;
use dual_euler::{Kind, Tolerances};
use rand::{Rng, SeedableRng, rngs::StdRng};

/// One description per entry, as a user writes it.
fn descriptions() -> Vec<(Description, &'static str)> {
    let json = [
        r#"{"problem": "euler", "convention": "ZXZ"}"#,
        r#"{"problem": "euler", "convention": "xyz"}"#,
        r#"{"problem": "davenport", "axes": [[0, 0, 1], [1, 0.3, 0], [0.2, 1, 0.1]]}"#,
        r#"{"problem": "davenport", "axes": [[0, 0, 1], [1, 0, 0], [0, 0, 1]], "extrinsic": true}"#,
        r#"{"problem": "dual_zxz"}"#,
        r#"{"problem": "screw", "lines": [
            {"direction": [0, 0, 1], "point": [0, 0, 0]},
            {"direction": [1, 0.2, 0], "point": [0, 0, 0.5]},
            {"direction": [0.1, 0.3, 1], "point": [0.4, 0, 1]}]}"#,
        r#"{"problem": "ik3c", "robot": {"degrees": true,
            "links": [{"alpha": -30, "a": 35}, {"alpha": 70, "a": 0}, {"alpha": 0, "a": 30}]}}"#,
        r#"{"problem": "kappa", "alpha": 1.5}"#,
    ];
    json.iter()
        .map(|j| (serde_json::from_str(j).expect(j), *j))
        .collect()
}

fn random_set(rng: &mut StdRng, slides: bool) -> Set<f64> {
    core::array::from_fn(|_| {
        Screw::new(
            rng.random_range(-3.0..3.0),
            if slides {
                rng.random_range(-2.0..2.0)
            } else {
                0.0
            },
        )
    })
}

fn distance(a: &Input<f64>, b: &Input<f64>) -> f64 {
    match (a, b) {
        (Input::Rotation(a), Input::Rotation(b)) => (a.matrix() - b.matrix()).abs().max(),
        (Input::Motion(a), Input::Motion(b)) => {
            (a.to_homogeneous() - b.to_homogeneous()).abs().max()
        }
        _ => f64::INFINITY,
    }
}

#[test]
fn every_entry_is_listed_and_named() {
    let names: Vec<_> = descriptions().iter().map(|(d, _)| d.name()).collect();
    for n in Description::NAMES {
        assert!(names.contains(n), "{n} has no description in this test");
    }
    assert_eq!(
        Description::NAMES,
        &["euler", "davenport", "dual_zxz", "screw", "ik3c", "kappa"]
    );
}

#[test]
fn answers_compose_back_to_random_inputs() {
    let mut rng = StdRng::seed_from_u64(27);
    let tol = Tolerances::default();
    for (d, json) in descriptions() {
        let solver = d.build::<f64>(&tol).expect(json);
        assert_eq!(solver.input(), d.input());
        let slides = d.input() == InputKind::Motion;
        let mut regular = 0;
        for _ in 0..300 {
            let known = random_set(&mut rng, slides);
            let input = solver.compose(&known);
            let answer = solver.decompose(&input).expect(json);
            // The kind first: a random input of these problems is regular, or (3C, whose
            // angles the limits do not restrict here) regular too.
            assert!(answer.kind().is_exact(), "{json}: {:?}", answer.kind());
            regular += usize::from(answer.kind() == Kind::Regular);
            let slots = answer.slots();
            assert!(answer.exact_count() >= 1);
            for s in &slots[..answer.exact_count()] {
                let back = solver.compose(s);
                assert!(distance(&back, &input) < 1e-9, "{json}: {s:?}");
            }
            // The record holds the slots, field by field.
            let rec = problem::record(&answer);
            assert_eq!(rec.len(), RECORD_WIDTH);
            for (k, s) in slots.iter().enumerate() {
                for i in 0..3 {
                    assert_eq!(rec[3 * k + i].to_bits(), s[i].angle.to_bits());
                    assert_eq!(rec[6 + 3 * k + i].to_bits(), s[i].slide.to_bits());
                }
            }
            assert_eq!(rec[26] as usize, answer.exact_count());
        }
        assert!(regular > 290, "{json}: {regular} of 300 regular");
    }
}

#[test]
fn a_lock_is_recorded_with_its_combination() {
    let d: Description =
        serde_json::from_str(r#"{"problem": "euler", "convention": "ZXZ"}"#).unwrap();
    let solver = d.build::<f64>(&Tolerances::default()).unwrap();
    let locked = solver.compose(&angles_set([0.3, 0.0, 0.2]));
    let a = solver.decompose(&locked).unwrap();
    assert_eq!(a.kind(), Kind::GimbalLock);
    let rec = problem::record(&a);
    let at = |name: &str| {
        let mut k = 0;
        for f in RECORD {
            if f.name == name {
                return k;
            }
            k += f.width;
        }
        panic!("no field {name}")
    };
    assert_eq!(rec[at("lock_combination")], 1.0);
    assert!((rec[at("lock_value")] - 0.5).abs() < 1e-15);
    assert_eq!(rec[at("exact_count")], 1.0);
    assert!(rec[at("other_angles")].is_nan());
}

#[test]
fn descriptions_refuse_what_they_do_not_have() {
    for (json, says) in [
        (
            r#"{"problem": "euler", "convention": "ZXZ", "axes": []}"#,
            "unknown field `axes`",
        ),
        (
            r#"{"problem": "euler", "convention": "ZZX"}"#,
            "not one of the 24",
        ),
        (r#"{"problem": "kepler"}"#, "unknown variant `kepler`"),
        (r#"{"convention": "ZXZ"}"#, "missing field `problem`"),
        (
            r#"{"problem": "dual_zxz", "lines": 1}"#,
            "unknown field `lines`",
        ),
    ] {
        let e = serde_json::from_str::<Description>(json).unwrap_err();
        assert!(e.to_string().contains(says), "{json}: {e}");
    }
    // Parallel consecutive axes: the library's typed error, naming them.
    let d: Description = serde_json::from_str(
        r#"{"problem": "davenport", "axes": [[0, 0, 1], [0, 0, 2], [1, 0, 0]]}"#,
    )
    .unwrap();
    let e = d.build::<f64>(&Tolerances::default()).unwrap_err();
    assert!(e.to_string().contains("n1 and n2 are parallel"), "{e}");
}

#[test]
fn the_other_input_kind_is_a_typed_error() {
    for (d, json) in descriptions() {
        let solver: Solver<f64> = d.build(&Tolerances::default()).unwrap();
        let other = match solver.input() {
            InputKind::Rotation => Input::Motion(nalgebra::Isometry3::identity()),
            InputKind::Motion => Input::Rotation(nalgebra::Rotation3::identity()),
        };
        let e = solver.decompose(&other).unwrap_err();
        assert!(
            e.to_string()
                .starts_with(&format!("{} decomposes {}", d.name(), d.input().name())),
            "{json}: {e}"
        );
    }
}

#[test]
fn followers_are_continuous_along_a_path() {
    let tol = Tolerances::default();
    for (d, json) in descriptions() {
        let solver = d.build::<f64>(&tol).unwrap();
        let slides = d.input() == InputKind::Motion;
        // A path that winds its first angle past pi.
        let at = |t: f64| -> Set<f64> {
            [
                Screw::new(2.5 + 2.0 * t, if slides { 0.3 + t } else { 0.0 }),
                Screw::new(0.7 + 0.2 * t, if slides { -0.2 } else { 0.0 }),
                Screw::new(-1.0 + t, if slides { 0.5 - t } else { 0.0 }),
            ]
        };
        let first = solver.decompose(&solver.compose(&at(0.0))).unwrap();
        let mut prev = solver.first(&first).expect(json);
        // The first frame may be either set; follow from the known one.
        if (prev[1].angle - 0.7).abs() > 1e-9 {
            prev = at(0.0);
        }
        for k in 1..=100 {
            let t = 0.01 * f64::from(k);
            let input = solver.compose(&at(t));
            let answer = solver.decompose(&input).unwrap();
            let next = solver.follow(&input, &prev, &answer).expect(json);
            let want = at(t);
            for i in 0..3 {
                assert!(
                    (next[i].angle - want[i].angle).abs() < 1e-8
                        && (next[i].slide - want[i].slide).abs() < 1e-8,
                    "{json} frame {k}: {next:?} vs {want:?}"
                );
            }
            prev = next;
        }
    }
}

#[test]
fn bulk_records_mark_failed_items_invalid() {
    let d: Description =
        serde_json::from_str(r#"{"problem": "euler", "convention": "zyx"}"#).unwrap();
    let solver = d.build::<f64>(&Tolerances::default()).unwrap();
    let good = solver.compose(&angles_set([0.1, 0.2, 0.3]));
    let inputs = [
        Ok(good),
        Err(dual_euler::Error::NonFinite {
            what: "rotation",
            index: 4,
        }),
    ];
    let mut rec = vec![0.0; 2 * RECORD_WIDTH];
    let mut kinds = vec![Kind::Regular; 2];
    let first =
        problem::decompose_each(&solver, 2, |i| inputs[i].clone(), &mut rec, &mut kinds).unwrap();
    assert_eq!(kinds, [Kind::Regular, Kind::Invalid]);
    assert_eq!(first.map(|(i, _)| i), Some(1));
    assert!(
        rec[RECORD_WIDTH..RECORD_WIDTH + 12]
            .iter()
            .all(|x| x.is_nan())
    );
    assert!((rec[0] - 0.1).abs() < 1e-15);
    let short =
        problem::decompose_each(&solver, 2, |i| inputs[i].clone(), &mut rec[1..], &mut kinds);
    assert!(short.is_err());
}
