//! SVG drawings: any text gives strokes or an error, never a panic or unbounded work.
#![no_main]
use libfuzzer_sys::fuzz_target;
use scriber::task::svg::{svg_strokes_from_str, SvgOptions};

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let options = SvgOptions {
            width: Some(0.2),
            ..SvgOptions::default()
        };
        let _ = svg_strokes_from_str(text, "fuzz.svg", &options);
    }
});
