//! The validation and benchmark cases of sphkit, as a library.
//!
//! Each module builds one published set-up with [`sphkit_geometry`] and the built-in kernels,
//! materials and boundaries, returns a [`sphkit::Simulation`] ready to run, and carries the
//! analytic or published solution it is measured against. The examples in `examples/` are short
//! scripts over these modules (they choose the size, run, print and draw), and the physics tests
//! in `tests/` run the same set-ups at coarse resolution, so that an example and its test can
//! never drift apart. A user starting a vessel of their own copies the closest module: the
//! channel, pipe and bifurcation cases show the lifecycle inlets and outlets, `carotid` a
//! three-dimensional vessel tree with a Womersley inlet and elastic walls.
//!
//! | module | set-up | reference |
//! |---|---|---|
//! | [`poiseuille`] | start-up of plane Poiseuille flow | Morris, Fox & Zhu 1997 |
//! | [`taylor_green`] | 2D Taylor–Green vortex, periodic box | analytic decay |
//! | [`channel`] | 2D channel with each boundary strategy, any angle | Poiseuille profile |
//! | [`couette`] | start-up of plane Couette flow, any kernel and material | Morris, Fox & Zhu 1997 |
//! | [`pipe`] | 3D pipe, lifecycle inlet and outlet on discs | Hagen–Poiseuille profile |
//! | [`bifurcation`] | 2D Y-bifurcation filled from empty | mass balance, flow split |
//! | [`womersley`] | pulsatile channel and pipe | Womersley 1955 |
//! | [`shear_thinning`] | shear-thinning blood in a periodic channel and pipe | exact steady profile |
//! | [`plate`] | oscillating cantilever plate | Gray, Monaghan & Swift 2001 |
//! | [`elastic_channel`] | channel between elastic walls | thin-layer compression |
//! | [`step`] | backward-facing step, laminar and the paper's Re = 5000 | Erturk 2008 |
//! | [`carotid`] | idealised carotid bifurcation | Topalovic et al., ICA:ECA split |
//!
//! [`figures`] draws the PNG figures every example writes (labelled axes, colour bars).

#![warn(missing_docs)]

pub mod bifurcation;
pub mod carotid;
pub mod channel;
pub mod couette;
pub mod elastic_channel;
pub mod figures;
pub mod pipe;
pub mod plate;
pub mod poiseuille;
pub mod shear_thinning;
pub mod step;
pub mod taylor_green;
pub mod womersley;

/// Ends an example's `main`: exit status 0 when its own check holds, 1 when it fails, and 2 on
/// an error (printed after the example's name), so that CI can tell a failed check from a crash.
pub fn finish(name: &str, result: sphkit::Result<bool>) -> ! {
    match result {
        Ok(true) => std::process::exit(0),
        Ok(false) => std::process::exit(1),
        Err(e) => {
            eprintln!("{name}: error: {e}");
            std::process::exit(2);
        }
    }
}
