//! The common ending of every example: exit 0 when its own check holds, 1 when it fails, 2 on an
//! error (printed with the example's name).

#![allow(dead_code)]

/// Exits the process according to the example's result.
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
