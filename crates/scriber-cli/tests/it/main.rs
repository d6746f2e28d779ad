//! Integration tests of the `scriber` command, in one test binary: what it prints, what it
//! writes, and how it fails. One module per command (`eval`, `robot`, `draw`), per output
//! (`outputs/`), and per kind of input or fault: bad scenario files, URDF robots, the verdict,
//! the committed corpus of bad inputs, the catalogue of errors in `docs/errors.md`, and faults
//! while writing. Every test works in a fresh temporary folder; the helpers they share are in
//! `common.rs`.

mod bad_inputs;
mod bad_scenarios;
mod common;
mod draw;
mod errors_doc;
mod eval;
mod export;
mod faults;
mod outputs;
mod place;
mod robot;
mod sweep;
mod urdf;
mod verdict;
