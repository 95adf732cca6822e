//! Built-in boundary strategies for sphkit, implemented through sphkit's public
//! [`Boundary`](sphkit::Boundary) trait only, as a user's strategy would be. They are
//! interchangeable: a simulation switches strategy by changing the boundary it is built with.
//!
//! * [`Lifecycle`]: the paper's mother / new-born / adult / killer / dying particle lifecycle
//!   (section 4.3 of the reference paper): any number of inlets and outlets of any shape.
//! * [`Planes`]: birth and death planes (the paper's first solution, section 4.2, and the
//!   DualSPHysics-style buffer threshold).
//! * [`OutletPressure`]: how a lifecycle outlet's pressure is set: [`FixedPressure`],
//!   [`PrescribedPressure`] `p(t)`, or the three-element [`Windkessel`] driven by the outlet's
//!   flow.
//! * [`Periodic`]: the domain wraps along chosen axes (inlet and outlet must match).
//! * [`MovingWall`]: wall particles with a prescribed velocity, translating (a piston) or
//!   sliding along themselves (a driven lid).
//! * [`profiles`]: prescribed inlet velocities (uniform, parabolic, Womersley, user functions).

#![warn(missing_docs)]

mod lifecycle;
mod moving_wall;
mod outlet_pressure;
mod periodic;
mod planes;
pub mod profiles;

pub use lifecycle::{nearest_distance, FlowCounter, Inlet, Lifecycle, LifecycleStats, Outlet, Prescribed, PressureFn};
pub use moving_wall::{MotionFn, MovingWall};
pub use outlet_pressure::{FixedPressure, OutletPressure, PrescribedPressure, Windkessel};
pub use periodic::Periodic;
pub use planes::{BirthPlane, DeathPlane, Planes, PlanesStats};
