//! Life status of a particle, with the integer codes of the reference paper (section 4.3).

use serde::{Deserialize, Serialize};

/// What a particle is and how the solver treats it.
///
/// The integer code ([`LifeStatus::code`]) is what output files carry; the fluid codes are those of
/// Topalovic et al. (section 4.3): mother −1, new-born 0, adult 1, dying 2, killer −2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LifeStatus {
    /// Fixed particle behind an inlet; new-borns copy themselves once they lose contact with every
    /// mother. In the physics it acts like a wall particle moving with the velocity its boundary
    /// prescribes (pressure and density extrapolated from the fluid), so that the fluid at the
    /// inlet has a complete kernel support.
    Mother,
    /// Inlet particle with prescribed velocity.
    NewBorn,
    /// Free particle (fluid or solid) integrated by the full SPH equations.
    Adult,
    /// Outlet particle whose state is frozen except its position.
    Dying,
    /// Fixed particle at an outlet; adults touching one become dying. Takes no part in the physics
    /// (a marker).
    Killer,
    /// Fixed wall dummy particle (no-slip, pressure extrapolated from the fluid).
    Wall,
}

impl LifeStatus {
    /// The integer code written to output files.
    pub const fn code(self) -> i32 {
        match self {
            LifeStatus::Mother => -1,
            LifeStatus::NewBorn => 0,
            LifeStatus::Adult => 1,
            LifeStatus::Dying => 2,
            LifeStatus::Killer => -2,
            LifeStatus::Wall => -3,
        }
    }

    /// Inverse of [`LifeStatus::code`].
    pub const fn from_code(code: i32) -> Option<Self> {
        match code {
            -1 => Some(LifeStatus::Mother),
            0 => Some(LifeStatus::NewBorn),
            1 => Some(LifeStatus::Adult),
            2 => Some(LifeStatus::Dying),
            -2 => Some(LifeStatus::Killer),
            -3 => Some(LifeStatus::Wall),
            _ => None,
        }
    }

    /// Markers (killers) only steer the lifecycle: they exert no force and carry no density, so
    /// that an outlet of killers does not act as a wall.
    pub const fn is_marker(self) -> bool {
        matches!(self, LifeStatus::Killer)
    }

    /// Fixed particles whose pressure, density and (dummy) velocity are extrapolated from the
    /// fluid (Adami et al. 2012): walls and mothers.
    pub const fn is_wall_like(self) -> bool {
        matches!(self, LifeStatus::Wall | LifeStatus::Mother)
    }

    /// Particles whose density and velocity evolve by the SPH equations (adults and new-borns; the
    /// velocity of new-borns is then overwritten by their boundary's prescription).
    pub const fn is_integrated(self) -> bool {
        matches!(self, LifeStatus::Adult | LifeStatus::NewBorn)
    }

    /// Particles that count as fluid for wall extrapolation and density diffusion.
    pub const fn is_fluid_like(self) -> bool {
        matches!(self, LifeStatus::Adult | LifeStatus::NewBorn | LifeStatus::Dying)
    }
}
