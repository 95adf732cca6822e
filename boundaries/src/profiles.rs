//! Prescribed inlet velocities: a user function of (initial position, time) → velocity, and the
//! built-in uniform, parabolic (channel and pipe) and Womersley profiles.
//!
//! None of them needs the velocity to be perpendicular to the inlet: each is just a function.

use std::f64::consts::PI;
use std::sync::Arc;

use sphkit::nalgebra::Complex;
use sphkit::{Result, SphError, Vector};

/// A prescribed velocity `v(x0, t)` of a new-born particle with initial position `x0` at time `t`.
pub type VelocityFn<const D: usize> = Arc<dyn Fn(&Vector<D>, f64) -> Vector<D> + Send + Sync>;

/// A prescribed scalar of time, e.g. an outlet pressure `p(t)`.
pub type ScalarFn = Arc<dyn Fn(f64) -> f64 + Send + Sync>;

/// Wraps any closure as a [`VelocityFn`].
pub fn custom<const D: usize>(f: impl Fn(&Vector<D>, f64) -> Vector<D> + Send + Sync + 'static) -> VelocityFn<D> {
    Arc::new(f)
}

/// The same velocity everywhere and always.
pub fn uniform<const D: usize>(v: Vector<D>) -> VelocityFn<D> {
    Arc::new(move |_, _| v)
}

fn check_finite(name: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SphError::param(name, v, "must be finite"))
    }
}

fn unit<const D: usize>(name: &str, v: Vector<D>) -> Result<Vector<D>> {
    let n = v.norm();
    if !(n.is_finite() && n > 0.0) {
        return Err(SphError::param(name, n, "direction must be a non-zero finite vector"));
    }
    Ok(v / n)
}

/// Distance of `x` from the axis (pipe) or the mid-plane (channel) through `centre` along `dir`:
/// the part of `x − centre` perpendicular to `dir`.
fn off_axis<const D: usize>(x: &Vector<D>, centre: &Vector<D>, dir: &Vector<D>) -> f64 {
    let d = x - centre;
    (d - dir * d.dot(dir)).norm()
}

/// Plane-channel parabola `u_max (1 − s²/h²) dir`, `s` the distance from the mid-plane through
/// `centre` that contains `dir` (in 2D, the centre line); zero outside the channel.
pub fn parabolic_channel<const D: usize>(
    centre: Vector<D>,
    dir: Vector<D>,
    half_width: f64,
    u_max: f64,
) -> Result<VelocityFn<D>> {
    sphkit::error::check_positive("half_width", half_width)?;
    check_finite("u_max", u_max)?;
    let dir = unit("dir", dir)?;
    if D == 3 {
        return Err(SphError::param(
            "dimension",
            3.0,
            "a 3D channel needs its mid-plane normal: use parabolic_channel_3d",
        ));
    }
    Ok(Arc::new(move |x, _| {
        let s = off_axis(x, &centre, &dir) / half_width;
        dir * (u_max * (1.0 - s * s).max(0.0))
    }))
}

/// Pipe parabola `u_max (1 − r²/R²) dir` about the axis through `centre` along `dir`.
pub fn parabolic_pipe<const D: usize>(
    centre: Vector<D>,
    dir: Vector<D>,
    radius: f64,
    u_max: f64,
) -> Result<VelocityFn<D>> {
    sphkit::error::check_positive("radius", radius)?;
    check_finite("u_max", u_max)?;
    let dir = unit("dir", dir)?;
    Ok(Arc::new(move |x, _| {
        let s = off_axis(x, &centre, &dir) / radius;
        dir * (u_max * (1.0 - s * s).max(0.0))
    }))
}

/// J0 and J1 of complex argument by their power series (80 terms: 1e-15 for |z| ≤ 20).
pub fn bessel_j0_j1(z: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
    let q = -(z * z) / 4.0;
    let (mut t0, mut t1) = (Complex::new(1.0, 0.0), z / 2.0);
    let (mut j0, mut j1) = (t0, t1);
    for k in 1..80 {
        let k = k as f64;
        t0 = t0 * q / (k * k);
        t1 = t1 * q / (k * (k + 1.0));
        j0 += t0;
        j1 += t1;
    }
    (j0, j1)
}

/// Geometry of a Womersley profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WomersleyGeometry {
    /// Circular pipe of radius R.
    Pipe {
        /// Radius R.
        radius: f64,
    },
    /// Plane channel of half-width h (walls at ±h).
    Channel {
        /// Half-width h.
        half_width: f64,
    },
}

/// Fully developed pulsatile flow in a rigid pipe or channel (validation.md section 2), built
/// from the harmonics of the driving pressure gradient `−(1/ρ)∂p/∂x = K0 + Re Σ_n K_n e^{i n ω t}`
/// or, equivalently, of the flow rate.
#[derive(Debug, Clone)]
pub struct Womersley {
    geometry: WomersleyGeometry,
    nu: f64,
    omega: f64,
    k0: f64,
    harmonics: Vec<Complex<f64>>,
    /// Per harmonic, its argument scale and the shape function's wall value (`J0(Λ)` or
    /// `cosh s`): the same for every point, and half the cost of a profile value if recomputed.
    scales: Vec<(Complex<f64>, Complex<f64>)>,
}

impl Womersley {
    /// From the pressure-gradient harmonics: `k0` the mean, `k[n−1]` the complex amplitude of
    /// harmonic n (frequency n ω).
    pub fn from_pressure_gradient(
        geometry: WomersleyGeometry,
        nu: f64,
        omega: f64,
        k0: f64,
        k: Vec<Complex<f64>>,
    ) -> Result<Self> {
        sphkit::error::check_positive("nu", nu)?;
        sphkit::error::check_positive("omega", omega)?;
        match geometry {
            WomersleyGeometry::Pipe { radius } => sphkit::error::check_positive("radius", radius)?,
            WomersleyGeometry::Channel { half_width } => sphkit::error::check_positive("half_width", half_width)?,
        }
        check_finite("k0", k0)?;
        for (n, kn) in k.iter().enumerate() {
            check_finite(&format!("k[{n}].re"), kn.re)?;
            check_finite(&format!("k[{n}].im"), kn.im)?;
        }
        Ok(Self { geometry, nu, omega, k0, harmonics: k, scales: Vec::new() }.with_scales())
    }

    /// From the flow-rate Fourier series `Q(t) = Q0 + Re Σ_n Q_n e^{i n ω t}` (volume flow for a
    /// pipe, flow per unit depth for a channel).
    pub fn from_flow_rate(
        geometry: WomersleyGeometry,
        nu: f64,
        omega: f64,
        q0: f64,
        q: Vec<Complex<f64>>,
    ) -> Result<Self> {
        let mut w = Self::from_pressure_gradient(geometry, nu, omega, 0.0, Vec::new())?;
        check_finite("q0", q0)?;
        for (n, qn) in q.iter().enumerate() {
            check_finite(&format!("q[{n}].re"), qn.re)?;
            check_finite(&format!("q[{n}].im"), qn.im)?;
        }
        let unit_q0 = w.mean_flow(1.0);
        w.k0 = q0 / unit_q0;
        w.harmonics = q.iter().enumerate().map(|(n, qn)| qn / w.flow_factor(n + 1)).collect();
        Ok(w.with_scales())
    }

    fn with_scales(mut self) -> Self {
        self.scales = (1..=self.harmonics.len())
            .map(|n| {
                let z = self.arg(n);
                let wall = match self.geometry {
                    WomersleyGeometry::Pipe { .. } => bessel_j0_j1(z).0,
                    WomersleyGeometry::Channel { .. } => z.cosh(),
                };
                (z, wall)
            })
            .collect();
        self
    }

    /// Womersley number α = L √(ω/ν), L the radius or half-width.
    pub fn alpha(&self) -> f64 {
        self.length() * (self.omega / self.nu).sqrt()
    }

    fn length(&self) -> f64 {
        match self.geometry {
            WomersleyGeometry::Pipe { radius } => radius,
            WomersleyGeometry::Channel { half_width } => half_width,
        }
    }

    fn mean_flow(&self, k0: f64) -> f64 {
        let l = self.length();
        match self.geometry {
            WomersleyGeometry::Pipe { .. } => PI * k0 * l.powi(4) / (8.0 * self.nu),
            WomersleyGeometry::Channel { .. } => 2.0 * k0 * l.powi(3) / (3.0 * self.nu),
        }
    }

    /// Complex argument scale of harmonic n: Λ = i^{3/2} α_n (pipe), s = √i α_n (channel).
    fn arg(&self, n: usize) -> Complex<f64> {
        let a = self.alpha() * (n as f64).sqrt();
        let r = std::f64::consts::FRAC_1_SQRT_2;
        match self.geometry {
            WomersleyGeometry::Pipe { .. } => Complex::new(-r, r) * a,
            WomersleyGeometry::Channel { .. } => Complex::new(r, r) * a,
        }
    }

    /// Q_n / K_n for harmonic n.
    fn flow_factor(&self, n: usize) -> Complex<f64> {
        let l = self.length();
        let iw = Complex::new(0.0, self.omega * n as f64);
        let z = self.arg(n);
        match self.geometry {
            WomersleyGeometry::Pipe { .. } => {
                let (j0, j1) = bessel_j0_j1(z);
                (Complex::new(1.0, 0.0) - j1 * 2.0 / (z * j0)) * (PI * l * l) / iw
            }
            WomersleyGeometry::Channel { .. } => (Complex::new(1.0, 0.0) - z.tanh() / z) * (2.0 * l) / iw,
        }
    }

    /// Axial velocity at distance `s` from the axis (pipe) or mid-plane (channel) at time `t`.
    pub fn velocity(&self, s: f64, t: f64) -> f64 {
        let l = self.length();
        let x = (s / l).min(1.0);
        let mut u = match self.geometry {
            WomersleyGeometry::Pipe { .. } => self.k0 * l * l / (4.0 * self.nu) * (1.0 - x * x),
            WomersleyGeometry::Channel { .. } => self.k0 * l * l / (2.0 * self.nu) * (1.0 - x * x),
        };
        for (k, (kn, &(z, wall))) in self.harmonics.iter().zip(&self.scales).enumerate() {
            let n = k + 1;
            let iw = Complex::new(0.0, self.omega * n as f64);
            let shape = match self.geometry {
                WomersleyGeometry::Pipe { .. } => Complex::new(1.0, 0.0) - bessel_j0_j1(z * x).0 / wall,
                WomersleyGeometry::Channel { .. } => Complex::new(1.0, 0.0) - (z * x).cosh() / wall,
            };
            u += (kn / iw * shape * Complex::from_polar(1.0, self.omega * n as f64 * t)).re;
        }
        u
    }

    /// Flow rate at time `t` (volume flow for a pipe, per unit depth for a channel).
    pub fn flow_rate(&self, t: f64) -> f64 {
        let mut q = self.mean_flow(self.k0);
        for (k, kn) in self.harmonics.iter().enumerate() {
            let n = k + 1;
            q += (kn * self.flow_factor(n) * Complex::from_polar(1.0, self.omega * n as f64 * t)).re;
        }
        q
    }

    /// The profile as an inlet velocity about the axis (pipe) or mid-plane (channel) through
    /// `centre` along `dir`.
    pub fn into_velocity_fn<const D: usize>(self, centre: Vector<D>, dir: Vector<D>) -> Result<VelocityFn<D>> {
        let dir = unit("dir", dir)?;
        if D == 3 && matches!(self.geometry, WomersleyGeometry::Channel { .. }) {
            return Err(SphError::param(
                "dimension",
                3.0,
                "the channel profile is measured from a centre line: use it in 2D",
            ));
        }
        Ok(Arc::new(move |x, t| dir * self.velocity(off_axis(x, &centre, &dir), t)))
    }
}
