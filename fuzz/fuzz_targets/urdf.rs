//! URDF files: any text gives a model or an error, never a panic. Compiled to the default
//! tip and, when the file has one, to the link `tool0` (the UR seeds' flange).
#![no_main]
use libfuzzer_sys::fuzz_target;
use scriber::model::urdf;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = urdf::model_from_str(text, "fuzz.urdf", None);
        if text.contains("tool0") {
            let _ = urdf::model_from_str(text, "fuzz.urdf", Some("tool0"));
        }
    }
});
