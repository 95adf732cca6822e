//! Checkpoints: a run's whole state in one file, so that a long run can stop and go on later
//! with bitwise the same results as if it had never stopped.
//!
//! [`Simulation::write_checkpoint`](crate::Simulation::write_checkpoint) stores the particles,
//! the neighbour lists the next step starts from, time, step and time step, each boundary's own
//! state ([`Boundary::save_state`](crate::Boundary::save_state)) and any state of the caller's
//! (samples, counters), all in the compact binary encoding of the `postcard` crate.
//! [`Simulation::restore_checkpoint`](crate::Simulation::restore_checkpoint) loads them into a
//! simulation built the same way (same kernel, materials, boundaries and solver parameters: it
//! checks them and refuses a checkpoint of another set-up with [`SphError::Checkpoint`]).
//!
//! [`encode`] and [`decode`] are the encoding, public so that a boundary strategy or an
//! application can store its own state in the same way.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::{Result, SphError};

/// First bytes of every checkpoint file.
pub(crate) const MAGIC: &[u8; 8] = b"SPHKITCK";

/// Version of the layout after the magic bytes; bumped whenever the stored state changes.
/// Version 2: the body's length and CRC-32 after the header, the set-up's fingerprint.
/// Version 3: the neighbour lists as one table (offsets + indices); a store may carry no
/// stresses.
/// Version 4: the optional terms beside the solver parameters ([`crate::Terms`]).
/// Version 5: the Morris viscous term among them ([`crate::terms::MorrisViscosity`]).
/// Version 6: the open-boundary pressure term and shifting beside open boundaries among them
/// ([`crate::OpenBoundaryPressure`], [`crate::ParticleShifting::only_beside`]).
pub(crate) const VERSION: u32 = 6;

/// CRC-32 (IEEE) of `bytes`: detects every single-bit flip and every burst of up to 32 bits.
pub(crate) fn crc32(bytes: &[u8]) -> u32 {
    crc32fast::hash(bytes)
}

/// Appends `values` to a fingerprint as their exact bit patterns.
pub fn push_f64s(out: &mut Vec<u8>, values: impl IntoIterator<Item = f64>) {
    for v in values {
        out.extend_from_slice(&v.to_bits().to_le_bytes());
    }
}

/// Times at which a boundary samples a prescription `f(t)` for its fingerprint: spread over
/// seven decades, so that two profiles that differ anywhere in time are very unlikely to agree
/// at all of them, whatever the problem's time scale.
pub const FINGERPRINT_TIMES: [f64; 10] = [0.0, 1e-4, 1e-3, 0.0123, 0.1, 0.271, 0.5, 1.0, 3.7, 100.0];

/// Encodes `value` in the checkpoint encoding. `what` names it in an error.
pub fn encode<T: Serialize + ?Sized>(what: &str, value: &T) -> Result<Vec<u8>> {
    postcard::to_allocvec(value)
        .map_err(|e| SphError::Checkpoint { path: what.into(), reason: format!("encoding: {e}") })
}

/// Decodes what [`encode`] wrote. `what` names it in an error; trailing bytes are refused, since
/// they mean the bytes belong to something else.
pub fn decode<T: DeserializeOwned>(what: &str, bytes: &[u8]) -> Result<T> {
    let (value, rest) = postcard::take_from_bytes(bytes)
        .map_err(|e| SphError::Checkpoint { path: what.into(), reason: format!("decoding: {e}") })?;
    if !rest.is_empty() {
        return Err(SphError::Checkpoint {
            path: what.into(),
            reason: format!("{} bytes left over after decoding: written by another version?", rest.len()),
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_exact_and_trailing_bytes_are_refused() {
        let v: Vec<f64> = vec![0.1, -1.0 / 3.0, f64::MIN_POSITIVE, 1e300, -0.0];
        let bytes = encode("v", &v).unwrap();
        let back: Vec<f64> = decode("v", &bytes).unwrap();
        assert_eq!(
            v.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            back.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
        let mut longer = bytes.clone();
        longer.push(7);
        assert!(matches!(decode::<Vec<f64>>("v", &longer), Err(SphError::Checkpoint { .. })));
        assert!(matches!(decode::<Vec<f64>>("v", &bytes[..bytes.len() - 3]), Err(SphError::Checkpoint { .. })));
    }
}
