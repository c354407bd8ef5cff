//! Synthetic captures from known joint angles and translations, for tests and benchmarks:
//! segment poses made from the known screws of each joint (proximal to distal along the
//! chain), landmarks placed on the segments so that the ISB constructions give the segment
//! frames exactly, and marker labels from a [`MarkerMap`].
//!
//! Lengths are millimetres; the segment tables are adult proportions. The pelvis's hip
//! centre is where the Harrington regression puts it, so `HJC = "harrington"` and a virtual
//! hip-centre marker agree.

use crate::capture::Capture;
use crate::error::MocapError;
use crate::markers::{MarkerMap, Source};
use dual_euler::euler::Axis;
use dual_euler::jcs::{Joint, Side};
use dual_euler::screw::Screw;
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use std::collections::BTreeMap;

type V = Vector3<f64>;

/// The landmarks of a segment in its own frame (right side, millimetres).
pub fn local(segment: &str) -> Option<Vec<(&'static str, [f64; 3])>> {
    Some(match segment {
        // The hip centre at the Harrington position of these markers: PW = 240, PD = 150.
        "pelvis" => vec![
            ("ASIS_right", [0.0, 0.0, 120.0]),
            ("ASIS_left", [0.0, 0.0, -120.0]),
            ("PSIS_right", [-150.0, 0.0, 50.0]),
            ("PSIS_left", [-150.0, 0.0, -50.0]),
            ("HJC", [-45.9, -82.9, 86.5]),
        ],
        "femur" => vec![
            ("HJC", [0.0, 0.0, 0.0]),
            ("LE", [0.0, -420.0, 45.0]),
            ("ME", [0.0, -420.0, -45.0]),
        ],
        "tibia" => vec![
            ("MM", [0.0, 0.0, -35.0]),
            ("LM", [0.0, 0.0, 35.0]),
            ("MC", [0.0, 380.0, -40.0]),
            ("LC", [0.0, 380.0, 40.0]),
        ],
        "foot" => vec![
            ("CA", [0.0, 0.0, 0.0]),
            ("FM1", [180.0, 0.0, -40.0]),
            ("FM5", [180.0, 0.0, 40.0]),
        ],
        "thorax" => vec![
            ("IJ", [0.0, 0.0, 0.0]),
            ("C7", [-120.0, 30.0, 0.0]),
            ("PX", [0.0, -185.0, 0.0]),
            ("T8", [-120.0, -185.0, 0.0]),
        ],
        "humerus" => vec![
            ("GH", [0.0, 0.0, 0.0]),
            ("EL", [0.0, -300.0, 40.0]),
            ("EM", [0.0, -300.0, -40.0]),
        ],
        // The forearm's construction reads the humeral epicondyles: its point between them
        // is ELBOW_IN_FOREARM.
        "forearm" => vec![("US", [0.0, 0.0, 0.0]), ("RS", [0.0, 0.0, 50.0])],
        _ => return None,
    })
}

/// The forearm's point at the humeral epicondyles' midpoint (millimetres).
const ELBOW_IN_FOREARM: [f64; 3] = [0.0, 250.0, 0.0];

fn unpaired(segment: &str) -> bool {
    matches!(segment, "pelvis" | "thorax")
}

/// A segment's landmarks on `side`: the left side is the right one mirrored (`z -> -z`).
fn table(segment: &str, side: Side) -> BTreeMap<&'static str, V> {
    local(segment)
        .unwrap_or_default()
        .into_iter()
        .map(|(n, p)| {
            let mut v = V::from(p);
            if side == Side::Left && (!unpaired(segment) || n == "HJC") {
                v.z = -v.z;
            }
            (n, v)
        })
        .collect()
}

fn resolve(t: &BTreeMap<&str, V>, p: &dual_euler::jcs::Point) -> V {
    let names: Vec<&str> = p.names().collect();
    names.iter().map(|n| t[n]).sum::<V>() / names.len() as f64
}

fn unit(axis: Axis) -> V {
    V::ith(axis.index(), 1.0)
}

/// The known values of one joint on one side, per frame: clinical angles (radians) and
/// translations (millimetres), as [`dual_euler::jcs::JointAngles`] reports them.
#[derive(Clone, Debug)]
pub struct Known {
    /// The joint.
    pub joint: String,
    /// The side.
    pub side: Side,
    /// Per frame, the clinical angles.
    pub angles: Vec<[f64; 3]>,
    /// Per frame, the translations.
    pub translations: Vec<[f64; 3]>,
}

/// The raw screws of `joint` on `side` at frame `f` of `frames`: smooth motions (one cycle
/// over the trial) with the middle angle in the first frame's range, slides meeting the
/// joint's constraint (the hip turns about its centre, the elbow about the epicondyles'
/// midpoint, which the forearm's construction reads).
fn raw(j: &Joint, side: Side, k: usize, f: usize, frames: usize) -> [Screw<f64>; 3] {
    let t = std::f64::consts::TAU * f as f64 / frames.max(1) as f64;
    let phase = k as f64 * 0.7 + if side == Side::Left { 1.9 } else { 0.0 };
    let s = |i: f64| (t + phase + i).sin();
    let yxy = j.description().sequence == "YXY";
    let b = if yxy {
        (-1.5 + 0.9 * s(2.0)) * side.mirror(Axis::X, true)
    } else {
        0.3 + 0.8 * s(2.0)
    };
    let angles = [0.4 + 1.2 * s(1.0), b, -0.3 + 1.3 * s(3.0)];
    let slides: [f64; 3] = match j.name() {
        "hip" => [0.0; 3],
        "elbow" => {
            let m = j.solver().compose(angles.map(|a| Screw::new(a, 0.0)));
            let mut mf = V::from(ELBOW_IN_FOREARM);
            if side == Side::Left {
                mf.z = -mf.z;
            }
            let h = -(m.rotation * mf);
            let q = j.sequence();
            let r1 = nalgebra::Rotation3::from_axis_angle(
                &nalgebra::Unit::new_unchecked(unit(q[0])),
                angles[0],
            );
            let r2 = nalgebra::Rotation3::from_axis_angle(
                &nalgebra::Unit::new_unchecked(unit(q[1])),
                angles[1],
            );
            let e = Matrix3::from_columns(&[unit(q[0]), r1 * unit(q[1]), r1 * r2 * unit(q[2])]);
            (e.try_inverse().expect("the elbow's axes span") * h).into()
        }
        _ => [8.0 * s(4.0), -6.0 * s(5.0), 5.0 * s(6.0)],
    };
    core::array::from_fn(|i| Screw::new(angles[i], slides[i]))
}

/// The root segments' pose at frame `f`: walking along the lab's `x`, turning slowly.
fn root_pose(f: usize, frames: usize) -> Isometry3<f64> {
    let u = f as f64 / frames.max(1) as f64;
    let axis = nalgebra::Unit::new_normalize(V::new(0.2, 1.0, 0.1));
    Isometry3::from_parts(
        Translation3::new(-1000.0 + 2000.0 * u, 950.0, 150.0 * (6.0 * u).sin()),
        UnitQuaternion::from_axis_angle(&axis, 0.3 + 0.5 * (3.0 * u).sin()),
    )
}

fn label(map: &MarkerMap, side: Side, name: &str) -> Result<Vec<String>, MocapError> {
    let section = match side {
        Side::Right => &map.right,
        Side::Left => &map.left,
    };
    match section.get(name).or_else(|| map.body.get(name)) {
        Some(Source::One(l)) if l == crate::markers::HARRINGTON => Ok(Vec::new()),
        Some(Source::One(l)) => Ok(vec![l.clone()]),
        // A midpoint: every label at the landmark (their midpoint is the landmark).
        Some(Source::Midpoint(v)) => Ok(v.clone()),
        None => Err(MocapError::Map {
            what: "synthetic".into(),
            why: format!("no label for {name} on the {} side", side.name()),
        }),
    }
}

/// A capture of `frames` frames at `rate` Hz of `joints` (a chain: each joint's proximal
/// segment is a root, pelvis or thorax, or an earlier joint's distal segment) on both sides,
/// labelled by `map`, and the known values of each joint and side.
pub fn capture(
    joints: &[Joint],
    map: &MarkerMap,
    frames: usize,
    rate: f64,
) -> Result<(Capture, Vec<Known>), MocapError> {
    let mut labels: Vec<String> = Vec::new();
    let mut rows: Vec<BTreeMap<String, V>> = Vec::with_capacity(frames);
    let mut known: Vec<Known> = Vec::new();
    for j in joints {
        for side in Side::ALL {
            known.push(Known {
                joint: j.name().to_string(),
                side,
                angles: Vec::with_capacity(frames),
                translations: Vec::with_capacity(frames),
            });
        }
    }
    for f in 0..frames {
        let mut row: BTreeMap<String, V> = BTreeMap::new();
        for side in Side::ALL {
            let mut poses: BTreeMap<String, Isometry3<f64>> = BTreeMap::new();
            let root = root_pose(f, frames);
            for (k, j) in joints.iter().enumerate() {
                let d = j.description();
                let p = *poses.entry(d.proximal.clone()).or_insert(root);
                let (prox, dist) = (table(&d.proximal, side), table(&d.distal, side));
                let raw = raw(j, side, k, f, frames);
                let pp = p * Point3::from(resolve(&prox, &d.proximal_point));
                let m = j.solver().compose(raw);
                let d_rot = p.rotation * m.rotation;
                let dp = pp.coords + p.rotation * m.translation.vector;
                // The distal reference point in the distal segment's own frame (the hip
                // centre: the femur's origin; the elbow: US, the forearm's origin).
                let dp_local = if dist.is_empty() {
                    V::zeros()
                } else if j.name() == "hip" {
                    dist["HJC"]
                } else {
                    resolve(&dist, &d.distal_point)
                };
                let dpose = Isometry3::from_parts(Translation3::from(dp - d_rot * dp_local), d_rot);
                poses.insert(d.distal.clone(), dpose);
                let e = known
                    .iter_mut()
                    .find(|e| e.joint == j.name() && e.side == side)
                    .expect("pushed above");
                let q = j.sequence();
                e.angles.push(core::array::from_fn(|i| {
                    d.angles[i].sign * side.mirror(q[i], true) * raw[i].angle
                }));
                e.translations.push(core::array::from_fn(|i| {
                    side.mirror(q[i], false) * raw[i].slide
                }));
            }
            // Landmarks: distal segments first, the proximal ones override (the hip centre:
            // the pelvis's; the known motion keeps them together).
            let mut order: Vec<&String> = poses.keys().collect();
            order.sort_by_key(|s| unpaired(s));
            for seg in order.into_iter().rev() {
                let pose = poses[seg];
                for (n, v) in table(seg, side) {
                    let at = (pose * Point3::from(v)).coords;
                    for l in label(map, side, n)? {
                        row.entry(l).or_insert(at);
                    }
                }
            }
        }
        if f == 0 {
            labels = row.keys().cloned().collect();
        }
        rows.push(row);
    }
    let points = rows
        .iter()
        .flat_map(|r| labels.iter().map(|l| r[l].into()))
        .collect();
    Ok((Capture::from_arrays(labels, rate, "mm", points)?, known))
}
