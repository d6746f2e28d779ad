//! Scenario files: any text gives a scenario or an error, never a panic or a hang. Robot,
//! URDF and SVG files named in it resolve against `examples/`, as the seeds expect.
#![no_main]
use libfuzzer_sys::fuzz_target;
use scriber::task::scenario::Scenario;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let base = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples"));
        let _ = Scenario::from_str(text, "fuzz.toml", base, "fuzz");
    }
});
