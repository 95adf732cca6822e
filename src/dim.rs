//! Dimension aliases: vectors and second-order tensors over `const D: usize`.
//!
//! Every item of sphkit is generic over `D` with `D ∈ {1, 2, 3}`; impossible dimensions are
//! rejected at compile time by [`assert_dim`].

use nalgebra::{SMatrix, SVector};

/// A position, velocity or force in `D` dimensions.
pub type Vector<const D: usize> = SVector<f64, D>;

/// A second-order tensor (stress, velocity gradient) in `D` dimensions.
pub type Tensor<const D: usize> = SMatrix<f64, D, D>;

/// Fails to compile for `D` outside 1..=3, when evaluated in a const context of a generic item.
pub const fn assert_dim<const D: usize>() {
    assert!(D >= 1 && D <= 3, "sphkit supports D = 1, 2 or 3 only");
}

/// Volume of the unit ball's surface factor `S_D` in `∫ f dV = S_D ∫ f(r) r^(D-1) dr`:
/// 2 in 1D, 2π in 2D, 4π in 3D.
pub const fn sphere_factor<const D: usize>() -> f64 {
    match D {
        1 => 2.0,
        2 => 2.0 * std::f64::consts::PI,
        _ => 4.0 * std::f64::consts::PI,
    }
}

/// Converts a vector to the 3-component form ParaView expects, padding with zeros.
pub fn to_3d<const D: usize>(v: &Vector<D>) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (k, o) in out.iter_mut().enumerate().take(D) {
        *o = v[k];
    }
    out
}
