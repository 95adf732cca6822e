//! A straight 2D channel along any direction: its fluid on a lattice turned with it, its two
//! walls along polylines, its inlet and outlet sections.

use sphkit::{Result, SphError, Tensor, Vector};

use crate::openings::Opening;
use crate::walls::{polyline_wall, Side};
use crate::{finite, oriented_lattice, positive, Sample};

/// A straight channel of `width` from the centre of its inlet section `start` along `dir` for
/// `length`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Channel {
    start: Vector<2>,
    dir: Vector<2>,
    length: f64,
    width: f64,
}

impl Channel {
    /// The channel; refused for a non-finite start, a zero direction, or a length or width
    /// that is not finite and positive.
    pub fn new(start: Vector<2>, dir: Vector<2>, length: f64, width: f64) -> Result<Self> {
        finite("channel start", &start)?;
        for (name, v) in [("channel length", length), ("channel width", width), ("channel direction", dir.norm())] {
            positive(name, v)?;
        }
        Ok(Self { start, dir: dir.normalize(), length, width })
    }

    /// Unit vector along the channel.
    pub fn dir(&self) -> Vector<2> {
        self.dir
    }

    /// Unit vector across the channel (`dir` turned by +90°).
    pub fn across(&self) -> Vector<2> {
        Side::Left.normal(&self.dir)
    }

    /// Width.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Length.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Centre of the inlet section.
    pub fn start(&self) -> Vector<2> {
        self.start
    }

    /// Centre of the outlet section.
    pub fn end(&self) -> Vector<2> {
        self.start + self.dir * self.length
    }

    /// Channel coordinates of `x`: distance along from the inlet section, distance across from
    /// the centre line (positive towards [`Channel::across`]).
    pub fn to_channel(&self, x: &Vector<2>) -> (f64, f64) {
        let d = x - self.start;
        (d.dot(&self.dir), d.dot(&self.across()))
    }

    /// The fluid on the channel's lattice of spacing `dx` (axes along and across), from `from`
    /// to `to` along the channel (clamped to its length): `round(width/dx)` sites across,
    /// `dx` apart, the outermost half a spacing from the walls. Pass `from = dx` to leave the
    /// first layer to an inlet's new-borns.
    pub fn fluid(&self, dx: f64, from: f64, to: f64) -> Result<Vec<Vector<2>>> {
        let (from, to) = (from.max(0.0), to.min(self.length));
        let axes = Tensor::<2>::from_columns(&[self.dir, self.across()]);
        let origin = self.start + self.dir * from - self.across() * (0.5 * self.width);
        oriented_lattice(origin, axes, Vector::<2>::new((to - from).max(0.0), self.width), dx)
    }

    /// The two walls, `layers` layers of spacing `dx` each, the lower (towards −`across`) first,
    /// running on `extend` past both ends so that they cover the mothers behind an inlet and
    /// the kernel support past an outlet.
    pub fn walls(&self, dx: f64, layers: usize, extend: f64) -> Result<Vec<Sample<2>>> {
        if !(extend.is_finite() && extend >= 0.0) {
            return Err(SphError::param("wall extension past the ends", extend, "must be finite and ≥ 0"));
        }
        let (a, b) = (self.start - self.dir * extend, self.end() + self.dir * extend);
        let half = self.across() * (0.5 * self.width);
        let mut walls = polyline_wall(&[a - half, b - half], Side::Right, dx, layers)?;
        walls.extend(polyline_wall(&[a + half, b + half], Side::Left, dx, layers)?);
        Ok(walls)
    }

    /// The inlet section, the fluid entering along the channel, its sites on the channel's
    /// lattice of spacing `dx`.
    pub fn inlet(&self, dx: f64) -> Result<Opening<2>> {
        Opening::segment(self.start, self.dir, 0.5 * self.width, dx)
    }

    /// The outlet section at the channel's end.
    pub fn outlet(&self, dx: f64) -> Result<Opening<2>> {
        Opening::segment(self.end(), self.dir, 0.5 * self.width, dx)
    }
}
