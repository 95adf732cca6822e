//! Generalised Newtonian fluids: the viscous stress `τ = 2 μ(γ̇) D` with a viscosity that
//! depends on the shear rate `γ̇ = √(2 D:D)`, `D = (L + Lᵀ)/2`, the models that fit the
//! shear thinning of whole blood. The viscosity enters the accurate pairwise form of Morris et
//! al. (1997) with each particle's own `μ_i` of the step (`sphkit::terms::morris_viscosity`).

use serde::{Deserialize, Serialize};
use sphkit::error::{check_non_negative, check_positive};
use sphkit::{LocalFlow, Material, MaterialKind, Result, SphError};

use crate::EquationOfState;

/// Density of whole blood used with the published fits below, kg/m³.
pub const BLOOD_DENSITY: f64 = 1060.0;

/// A viscosity law `μ(γ̇)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type")]
pub enum ShearViscosity {
    /// Carreau–Yasuda (Yasuda, Armstrong & Cohen 1981):
    /// `μ = μ∞ + (μ0 − μ∞) [1 + (λγ̇)^a]^((n − 1)/a)`; `a = 2` is Carreau's law.
    CarreauYasuda {
        /// Zero-shear viscosity μ0, Pa·s.
        mu0: f64,
        /// Infinite-shear viscosity μ∞, Pa·s.
        mu_inf: f64,
        /// Time constant λ, s.
        lambda: f64,
        /// Power index n.
        n: f64,
        /// Transition exponent a.
        a: f64,
    },
    /// Cross (1965): `μ = μ∞ + (μ0 − μ∞) / (1 + (λγ̇)^m)`.
    Cross {
        /// Zero-shear viscosity μ0, Pa·s.
        mu0: f64,
        /// Infinite-shear viscosity μ∞, Pa·s.
        mu_inf: f64,
        /// Time constant λ, s.
        lambda: f64,
        /// Exponent m.
        m: f64,
    },
    /// Casson (1959), `√τ = √τ_y + √(μ_c γ̇)` above the yield stress, regularised after
    /// Papanastasiou (1987): `μ = (√μ_c + √(τ_y/γ̇) (1 − e^{−√(m γ̇)}))²`, which tends to
    /// Casson's law for `mγ̇ ≫ 1` and to the finite `(√μ_c + √(τ_y m))²` as `γ̇ → 0`, where the
    /// unregularised law is infinite.
    Casson {
        /// Yield stress τ_y, Pa.
        tau_y: f64,
        /// Casson viscosity μ_c (the high-shear limit), Pa·s.
        mu_c: f64,
        /// Regularisation time m, s.
        m: f64,
    },
    /// Power law (Ostwald–de Waele) `μ = k γ̇^(n−1)`, clamped to `[mu_min, mu_max]`, which it
    /// leaves at low shear (`n < 1`: infinite at rest) and at high shear.
    PowerLaw {
        /// Consistency k, Pa·sⁿ.
        k: f64,
        /// Power index n.
        n: f64,
        /// Lower bound of μ, Pa·s.
        mu_min: f64,
        /// Upper bound of μ, Pa·s.
        mu_max: f64,
    },
}

impl ShearViscosity {
    /// Cho & Kensey (1991, Biorheology 28:241) blood fit in Carreau form (a = 2): μ0 = 0.056
    /// Pa·s, μ∞ = 0.00345 Pa·s, λ = 3.313 s, n = 0.3568.
    pub fn carreau_cho_kensey_1991() -> Self {
        ShearViscosity::CarreauYasuda { mu0: 0.056, mu_inf: 0.00345, lambda: 3.313, n: 0.3568, a: 2.0 }
    }

    /// Cho & Kensey (1991, Biorheology 28:241) blood fit of the Cross law: μ0 = 0.056 Pa·s,
    /// μ∞ = 0.00345 Pa·s, λ = 1.007 s, m = 1.028.
    pub fn cross_cho_kensey_1991() -> Self {
        ShearViscosity::Cross { mu0: 0.056, mu_inf: 0.00345, lambda: 1.007, m: 1.028 }
    }

    /// The Casson constants of the HemeLB lattice-Boltzmann code (`CassonRheologyModel`:
    /// `√τ_y` = 0.1937 Pa^½, `√μ_c` = 0.055 (Pa·s)^½, i.e. τ_y = 0.0375 Pa, μ_c = 0.003025
    /// Pa·s), with the regularisation chosen so that the viscosity at rest is HemeLB's cap of
    /// the unregularised law, 0.16 Pa·s.
    pub fn casson_hemelb() -> Self {
        let (k0, k1, mu_rest): (f64, f64, f64) = (0.1937, 0.055, 0.16);
        let m = (mu_rest.sqrt() - k1).powi(2) / (k0 * k0);
        ShearViscosity::Casson { tau_y: k0 * k0, mu_c: k1 * k1, m }
    }

    /// The power law of Johnston et al. (2004, J. Biomech. 37:709) for blood: k = 0.035 Pa·sⁿ,
    /// n = 0.6, clamped to the Newtonian limits of Cho & Kensey's fit, [0.00345, 0.056] Pa·s.
    pub fn power_law_johnston_2004() -> Self {
        ShearViscosity::PowerLaw { k: 0.035, n: 0.6, mu_min: 0.00345, mu_max: 0.056 }
    }

    /// The names [`ShearViscosity::blood_fit`] knows, in the order an error lists them.
    pub const BLOOD_FITS: &'static str = "carreau (or carreau-yasuda), cross, casson, power-law";

    /// A published blood fit by name, as a command line or a configuration file gives it:
    /// `carreau` (or `carreau-yasuda`) and `cross` are Cho & Kensey's (1991), `casson` HemeLB's
    /// constants, `power-law` Johnston et al.'s (2004). Any other name is refused with the
    /// list of known ones.
    pub fn blood_fit(name: &str) -> Result<Self> {
        Ok(match name {
            "carreau" | "carreau-yasuda" => Self::carreau_cho_kensey_1991(),
            "cross" => Self::cross_cho_kensey_1991(),
            "casson" => Self::casson_hemelb(),
            "power-law" => Self::power_law_johnston_2004(),
            other => {
                return Err(SphError::UnknownName {
                    kind: "blood viscosity fit".into(),
                    name: other.into(),
                    known: Self::BLOOD_FITS.into(),
                })
            }
        })
    }

    /// The viscosity at shear rate `gamma` (≥ 0), Pa·s.
    pub fn mu(&self, gamma: f64) -> f64 {
        let gamma = gamma.max(0.0);
        match *self {
            ShearViscosity::CarreauYasuda { mu0, mu_inf, lambda, n, a } => {
                mu_inf + (mu0 - mu_inf) * (1.0 + (lambda * gamma).powf(a)).powf((n - 1.0) / a)
            }
            ShearViscosity::Cross { mu0, mu_inf, lambda, m } => {
                mu_inf + (mu0 - mu_inf) / (1.0 + (lambda * gamma).powf(m))
            }
            ShearViscosity::Casson { tau_y, mu_c, m } => {
                // √(τ_y/γ̇)(1 − e^{−x}) with x = √(mγ̇) is √(τ_y m)·(1 − e^{−x})/x, finite at rest.
                let x = (m * gamma).sqrt();
                let ratio = if x > 1e-8 { -(-x).exp_m1() / x } else { 1.0 - 0.5 * x };
                (mu_c.sqrt() + (tau_y * m).sqrt() * ratio).powi(2)
            }
            ShearViscosity::PowerLaw { k, n, mu_min, mu_max } => {
                if gamma == 0.0 {
                    if n < 1.0 {
                        mu_max
                    } else if n > 1.0 {
                        mu_min
                    } else {
                        k.clamp(mu_min, mu_max)
                    }
                } else {
                    (k * gamma.powf(n - 1.0)).clamp(mu_min, mu_max)
                }
            }
        }
    }

    /// The shear stress `μ(γ̇) γ̇` at shear rate `gamma`, Pa.
    pub fn stress(&self, gamma: f64) -> f64 {
        self.mu(gamma) * gamma.max(0.0)
    }

    /// The shear rate at which the shear stress is `tau` (≥ 0): the inverse of the flow curve,
    /// by bisection (`μ(γ̇)γ̇` increases with `γ̇` for every model here). What an exact steady
    /// profile needs: in a channel under a body force `F` the stress at distance `s` from the
    /// centre plane is `ρ F s`, and the velocity the integral of this shear rate from the wall.
    pub fn shear_rate_for_stress(&self, tau: f64) -> f64 {
        if tau <= 0.0 {
            return 0.0;
        }
        let (mut lo, mut hi) = (0.0, 1.0);
        while self.stress(hi) < tau {
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.stress(mid) < tau {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-15 * hi {
                break;
            }
        }
        0.5 * (lo + hi)
    }

    /// Checks the parameters, naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        match *self {
            ShearViscosity::CarreauYasuda { mu0, mu_inf, lambda, n, a } => {
                check_non_negative("mu_inf", mu_inf)?;
                check_positive("mu0", mu0)?;
                check_positive("lambda", lambda)?;
                check_positive("n", n)?;
                check_positive("a", a)?;
                limits(mu0, mu_inf)
            }
            ShearViscosity::Cross { mu0, mu_inf, lambda, m } => {
                check_non_negative("mu_inf", mu_inf)?;
                check_positive("mu0", mu0)?;
                check_positive("lambda", lambda)?;
                check_positive("m", m)?;
                limits(mu0, mu_inf)
            }
            ShearViscosity::Casson { tau_y, mu_c, m } => {
                check_non_negative("tau_y", tau_y)?;
                check_positive("mu_c", mu_c)?;
                check_positive("m", m)
            }
            ShearViscosity::PowerLaw { k, n, mu_min, mu_max } => {
                check_positive("k", k)?;
                check_positive("n", n)?;
                check_positive("mu_min", mu_min)?;
                check_positive("mu_max", mu_max)?;
                if mu_max < mu_min {
                    return Err(SphError::param("mu_max", mu_max, format!("must not be below mu_min = {mu_min}")));
                }
                Ok(())
            }
        }
    }
}

fn limits(mu0: f64, mu_inf: f64) -> Result<()> {
    if mu0 < mu_inf {
        return Err(SphError::param("mu0", mu0, format!("must not be below mu_inf = {mu_inf} (a shear-thinning law)")));
    }
    Ok(())
}

/// A weakly compressible generalised Newtonian fluid: the equation of state of
/// [`crate::NewtonianFluid`] and a shear-dependent viscosity ([`ShearViscosity`]), evaluated
/// for each particle once per step from the SPH shear rate and used by the Morris pair term
/// as `μ_i + μ_j`. The time step follows the largest `μ_i/ρ_i` of the step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeneralisedNewtonian {
    /// Reference density ρ0.
    pub rho0: f64,
    /// Reference (artificial) sound speed c0.
    pub c0: f64,
    /// The viscosity law.
    pub viscosity: ShearViscosity,
    /// Equation of state.
    pub eos: EquationOfState,
    /// Background pressure p_b added to the equation of state (0 by default).
    pub background_pressure: f64,
}

impl GeneralisedNewtonian {
    /// A fluid with the linear equation of state; validates the values.
    pub fn new(rho0: f64, c0: f64, viscosity: ShearViscosity) -> Result<Self> {
        Self { rho0, c0, viscosity, eos: EquationOfState::Linear, background_pressure: 0.0 }.validated()
    }

    /// Blood (ρ0 = [`BLOOD_DENSITY`]) with the viscosity law `viscosity` and sound speed `c0`.
    pub fn blood(c0: f64, viscosity: ShearViscosity) -> Result<Self> {
        Self::new(BLOOD_DENSITY, c0, viscosity)
    }

    /// Sets the background pressure.
    pub fn with_background_pressure(mut self, p_b: f64) -> Result<Self> {
        self.background_pressure = p_b;
        self.validated()
    }

    /// Checks every parameter, naming the first bad one.
    pub fn validated(self) -> Result<Self> {
        check_positive("rho0", self.rho0)?;
        check_positive("c0", self.c0)?;
        if !self.background_pressure.is_finite() {
            return Err(SphError::param("background_pressure", self.background_pressure, "must be finite"));
        }
        self.eos.validate()?;
        self.viscosity.validate()?;
        Ok(self)
    }
}

impl<const D: usize> Material<D> for GeneralisedNewtonian {
    fn name(&self) -> &str {
        match self.viscosity {
            ShearViscosity::CarreauYasuda { .. } => "Carreau-Yasuda fluid",
            ShearViscosity::Cross { .. } => "Cross fluid",
            ShearViscosity::Casson { .. } => "Casson fluid",
            ShearViscosity::PowerLaw { .. } => "power-law fluid",
        }
    }

    fn validate(&self) -> Result<()> {
        self.validated().map(|_| ())
    }

    fn kind(&self) -> MaterialKind {
        MaterialKind::Fluid
    }

    fn rest_density(&self) -> f64 {
        self.rho0
    }

    fn sound_speed(&self) -> f64 {
        self.c0
    }

    fn pressure(&self, rho: f64) -> f64 {
        self.eos.pressure(self.rho0, self.c0, self.background_pressure, rho)
    }

    fn density(&self, p: f64) -> f64 {
        self.eos.density(self.rho0, self.c0, self.background_pressure, p)
    }

    fn pairwise_viscosity(&self, flow: &LocalFlow<D>) -> f64 {
        self.viscosity.mu(flow.shear_rate)
    }

    fn variable_viscosity(&self) -> bool {
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all() -> [ShearViscosity; 4] {
        [
            ShearViscosity::carreau_cho_kensey_1991(),
            ShearViscosity::cross_cho_kensey_1991(),
            ShearViscosity::casson_hemelb(),
            ShearViscosity::power_law_johnston_2004(),
        ]
    }

    #[test]
    fn blood_fits_are_found_by_name_and_an_unknown_name_is_refused() {
        assert_eq!(ShearViscosity::blood_fit("carreau").unwrap(), ShearViscosity::carreau_cho_kensey_1991());
        assert_eq!(ShearViscosity::blood_fit("carreau-yasuda").unwrap(), ShearViscosity::carreau_cho_kensey_1991());
        assert_eq!(ShearViscosity::blood_fit("cross").unwrap(), ShearViscosity::cross_cho_kensey_1991());
        assert_eq!(ShearViscosity::blood_fit("casson").unwrap(), ShearViscosity::casson_hemelb());
        assert_eq!(ShearViscosity::blood_fit("power-law").unwrap(), ShearViscosity::power_law_johnston_2004());
        match ShearViscosity::blood_fit("bingham") {
            Err(SphError::UnknownName { name, known, .. }) => {
                assert_eq!(name, "bingham");
                assert!(known.contains("casson"), "{known}");
            }
            other => panic!("expected an unknown-name error, got {other:?}"),
        }
    }

    #[test]
    fn carreau_matches_its_formula_and_limits() {
        let v = ShearViscosity::carreau_cho_kensey_1991();
        assert_eq!(v.mu(0.0), 0.056);
        // (1 + (3.313·100)²)^((0.3568 − 1)/2) by hand: 109 759.97^−0.3216 = 0.023765…
        let f = (1.0 + (3.313f64 * 100.0).powi(2)).powf((0.3568 - 1.0) / 2.0);
        assert!((v.mu(100.0) - (0.00345 + 0.05255 * f)).abs() < 1e-15);
        assert!((v.mu(100.0) - 0.0047).abs() < 1e-4, "{}", v.mu(100.0));
        assert!((v.mu(1e12) - 0.00345).abs() < 1e-9);
    }

    #[test]
    fn cross_matches_its_formula_and_limits() {
        let v = ShearViscosity::cross_cho_kensey_1991();
        assert_eq!(v.mu(0.0), 0.056);
        let g: f64 = 10.0;
        assert!((v.mu(g) - (0.00345 + 0.05255 / (1.0 + (1.007 * g).powf(1.028)))).abs() < 1e-15);
        assert!((v.mu(1e12) - 0.00345).abs() < 1e-9);
    }

    #[test]
    fn casson_follows_cassons_law_above_the_regularisation_and_is_finite_at_rest() {
        let v = ShearViscosity::casson_hemelb();
        let ShearViscosity::Casson { tau_y, mu_c, m } = v else { unreachable!() };
        assert!((tau_y - 0.0375).abs() < 1e-4 && (mu_c - 0.003025).abs() < 1e-9);
        // At rest: HemeLB's cap.
        assert!((v.mu(0.0) - 0.16).abs() < 1e-12, "{}", v.mu(0.0));
        assert!((v.mu(1e-14) - 0.16).abs() < 1e-6);
        // Well above 1/m the exponential is gone: √τ = √τ_y + √(μ_c γ̇).
        for g in [100.0, 1000.0] {
            assert!(m * g > 100.0);
            let casson = (tau_y.sqrt() + (mu_c * g).sqrt()).powi(2) / g;
            assert!((v.mu(g) / casson - 1.0).abs() < 1e-6, "γ̇ = {g}: {} against {casson}", v.mu(g));
        }
        assert!((v.mu(1e14) / mu_c - 1.0).abs() < 1e-4);
    }

    #[test]
    fn power_law_matches_its_formula_inside_its_bounds() {
        let v = ShearViscosity::power_law_johnston_2004();
        assert_eq!(v.mu(0.0), 0.056);
        assert!((v.mu(10.0) - 0.035 * 10f64.powf(-0.4)).abs() < 1e-15);
        assert_eq!(v.mu(1e9), 0.00345);
    }

    #[test]
    fn the_flow_curve_is_inverted() {
        for v in all() {
            for tau in [1e-3, 0.1, 0.47, 5.0] {
                let g = v.shear_rate_for_stress(tau);
                assert!((v.stress(g) / tau - 1.0).abs() < 1e-10, "{v:?}: τ = {tau}, γ̇ = {g}");
            }
            assert_eq!(v.shear_rate_for_stress(0.0), 0.0);
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        let bad = ShearViscosity::CarreauYasuda { mu0: 0.001, mu_inf: 0.01, lambda: 1.0, n: 0.5, a: 2.0 };
        assert!(bad.validate().unwrap_err().to_string().contains("mu0"));
        let bad = ShearViscosity::Casson { tau_y: 0.01, mu_c: 0.003, m: f64::NAN };
        assert!(GeneralisedNewtonian::blood(1.0, bad).unwrap_err().to_string().contains('m'));
        let bad = ShearViscosity::PowerLaw { k: 0.035, n: 0.6, mu_min: 0.1, mu_max: 0.01 };
        assert!(bad.validate().unwrap_err().to_string().contains("mu_max"));
    }
}
