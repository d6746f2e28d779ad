//! TOML robot files: any text gives a model or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use scriber::model::robot_file;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = robot_file::model_from_str(text, "fuzz.toml");
    }
});
