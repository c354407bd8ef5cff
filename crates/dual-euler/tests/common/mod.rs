//! Shared helpers of the integration tests: seeded random rotations, axes and angles.
#![allow(dead_code)]

use nalgebra::{Quaternion, RealField, Rotation3, Unit, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::StandardNormal;

pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

/// A uniformly random rotation: a normalized 4-D Gaussian quaternion.
pub fn random_quaternion(rng: &mut StdRng) -> UnitQuaternion<f64> {
    let q = Quaternion::new(
        rng.sample::<f64, _>(StandardNormal),
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
        rng.sample(StandardNormal),
    );
    UnitQuaternion::from_quaternion(q)
}

pub fn random_rotation(rng: &mut StdRng) -> Rotation3<f64> {
    random_quaternion(rng).to_rotation_matrix()
}

/// A uniformly random unit vector.
pub fn random_unit(rng: &mut StdRng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.sample::<f64, _>(StandardNormal),
            rng.sample(StandardNormal),
            rng.sample(StandardNormal),
        );
        if v.norm() > 1e-3 {
            return v.normalize();
        }
    }
}

/// Random axes with `|n1 x n2|` and `|n2 x n3|` above `min_sine`.
pub fn random_axes(rng: &mut StdRng, min_sine: f64) -> [Vector3<f64>; 3] {
    loop {
        let a = [random_unit(rng), random_unit(rng), random_unit(rng)];
        if a[0].cross(&a[1]).norm() > min_sine && a[1].cross(&a[2]).norm() > min_sine {
            return a;
        }
    }
}

/// A random angle in `[-pi, pi)`.
pub fn random_angle(rng: &mut StdRng) -> f64 {
    rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)
}

/// Largest entry of the difference of two rotations.
pub fn residual<T: RealField + Copy>(a: &Rotation3<T>, b: &Rotation3<T>) -> T {
    (a.matrix() - b.matrix())
        .iter()
        .fold(T::zero(), |m, x| m.max(x.abs()))
}

/// Distance of two angles modulo 2 pi.
pub fn angle_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

/// Largest angle distance of two sets.
pub fn set_distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3)
        .map(|k| angle_distance(a[k], b[k]))
        .fold(0.0, f64::max)
}

/// `R_n(angle)` with `n` normalized.
pub fn rot(n: &Vector3<f64>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Unit::new_normalize(*n), angle)
}
