//! Built-in boundary strategies for sphkit, implemented through sphkit's public
//! [`Boundary`](sphkit::Boundary) trait only, as a user's strategy would be.
//!
//! * [`Periodic`]: the domain wraps along chosen axes.

#![warn(missing_docs)]

mod periodic;

pub use periodic::Periodic;
