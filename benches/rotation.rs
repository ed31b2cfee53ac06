//! Time of the rotation kernels whose operations report §1.6 counts (`op_counts`), on f64.
//! `cargo bench --bench rotation`; under `cargo test --all-targets` each runs once.

use divan::black_box;
use uas::rotation::Quat;
use uas::rotation::kernels::{self, Mat3, Vec3};

fn main() {
    divan::main();
}

const M: Mat3<f64> = [[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]];
const Q: Quat<f64> = Quat { w: 0.5, x: 0.5, y: -0.5, z: 0.5 };
const V: Vec3<f64> = [1.0, 2.0, 3.0];

#[divan::bench]
fn compose_matrices() -> Mat3<f64> {
    kernels::mat_mul(black_box(&M), black_box(&M))
}

#[divan::bench]
fn compose_quaternions() -> Quat<f64> {
    kernels::hamilton(black_box(&Q), black_box(&Q))
}

#[divan::bench]
fn rotate_by_matrix() -> Vec3<f64> {
    kernels::mat_vec(black_box(&M), black_box(&V))
}

#[divan::bench]
fn rotate_sandwich() -> Vec3<f64> {
    kernels::rotate_sandwich(black_box(&Q), black_box(&V))
}

#[divan::bench]
fn rotate_sandwich_sparse() -> Vec3<f64> {
    kernels::rotate_sandwich_sparse(black_box(&Q), black_box(&V))
}

#[divan::bench]
fn rotate_two_cross() -> Vec3<f64> {
    kernels::rotate_two_cross(black_box(&Q), black_box(&V))
}

#[divan::bench]
fn normalise() -> Quat<f64> {
    kernels::normalise(black_box(&Q))
}
