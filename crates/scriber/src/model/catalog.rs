//! Built-in robot models, stored as robot files inside the library.
//!
//! | name | what |
//! | --- | --- |
//! | `ur3-report` | the founding report's arm, exactly as its tables give it |
//! | `ur3`, `ur3e`, `ur5`, `ur5e`, `ur10`, `ur10e`, `ur16e` | Universal Robots arms, published DH parameters, masses, centres of mass, ranges and rated torques |
//!
//! Each file cites the source of its figures in comments; `scriber robot export NAME`
//! prints it.

use super::{robot_file, urdf, Model};
use crate::error::{Error, Result};
use std::path::Path;

/// `(name, robot file text)` of every built-in model.
const BUILT_IN: &[(&str, &str)] = &[
    ("ur3-report", include_str!("../../robots/ur3-report.toml")),
    ("ur3", include_str!("../../robots/ur3.toml")),
    ("ur3e", include_str!("../../robots/ur3e.toml")),
    ("ur5", include_str!("../../robots/ur5.toml")),
    ("ur5e", include_str!("../../robots/ur5e.toml")),
    ("ur10", include_str!("../../robots/ur10.toml")),
    ("ur10e", include_str!("../../robots/ur10e.toml")),
    ("ur16e", include_str!("../../robots/ur16e.toml")),
];

/// Names of the built-in models.
pub fn names() -> impl Iterator<Item = &'static str> {
    BUILT_IN.iter().map(|(name, _)| *name)
}

/// The robot file text of a built-in model, comments included.
pub fn source(name: &str) -> Option<&'static str> {
    BUILT_IN.iter().find(|(n, _)| *n == name).map(|(_, text)| *text)
}

/// Loads a built-in model by name.
///
/// # Errors
/// [`Error::UnknownRobot`] for a name that is not built in.
pub fn load(name: &str) -> Result<Model> {
    match source(name) {
        Some(text) => robot_file::model_from_str(text, &format!("built-in {name}")),
        None => Err(Error::UnknownRobot {
            name: name.to_string(),
            known: names().collect::<Vec<_>>().join(", "),
        }),
    }
}

/// Loads a built-in model by name, or else a robot file or URDF file by path (relative to
/// the working directory).
///
/// # Errors
/// [`Error::UnknownRobot`] when `name_or_path` is neither; [`Error::Parse`] or
/// [`Error::InvalidUrdf`] for a bad file.
pub fn resolve(name_or_path: &str) -> Result<Model> {
    resolve_with(name_or_path, None, Path::new("."))
}

/// Loads a built-in model by name, or else the file `base/name`: a URDF (a file that starts
/// with an XML tag) compiled up to the link `tip` (see [`urdf`]), or a robot file. Scenario
/// files and the command line both name robots through this function.
///
/// # Errors
/// [`Error::UnknownRobot`] when `name` is neither a built-in name nor an existing file;
/// [`Error::Parse`] or [`Error::InvalidUrdf`] for a bad file; [`Error::InvalidModel`] for a
/// `tip` given with a model that is not a URDF.
pub fn resolve_with(name: &str, tip: Option<&str>, base: &Path) -> Result<Model> {
    let no_tip = || -> Result<()> {
        match tip {
            Some(tip) => Err(Error::InvalidModel {
                field: "tip",
                problem: format!(
                    "`{tip}` given, but `{name}` is not a URDF file: only URDF models have a choice of tip link"
                ),
            }),
            None => Ok(()),
        }
    };
    if source(name).is_some() {
        no_tip()?;
        return load(name);
    }
    let path = base.join(name);
    // Anything that exists goes to the reader, which refuses directories and devices.
    if path.exists() {
        let source_name = path.display().to_string();
        // Read to the larger URDF bound; a TOML robot file is held to its own below.
        let text = crate::io::read_text_file(&path, "robot file", crate::io::MAX_URDF_BYTES)?;
        // A `.urdf` file is read as URDF whatever it holds, so that a broken one gets the XML
        // reader's message rather than the TOML reader's.
        let urdf_named = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("urdf"));
        if urdf_named || urdf::looks_like_urdf(&text) {
            return urdf::model_from_str(&text, &source_name, tip);
        }
        if text.len() as u64 > crate::io::MAX_ROBOT_FILE_BYTES {
            return Err(Error::Parse {
                source_name,
                message: format!(
                    "cannot read the robot file: the file is larger than the limit for robot files, {}",
                    crate::error::describe_size(crate::io::MAX_ROBOT_FILE_BYTES)
                ),
            });
        }
        no_tip()?;
        return robot_file::model_from_str(&text, &source_name);
    }
    load(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_loads() {
        for name in names() {
            let model = load(name).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(model.name(), name);
            assert!(model.dof() >= 1);
        }
    }

    #[test]
    fn unknown_name_lists_the_known_ones() {
        let err = resolve("no-such-arm").unwrap_err().to_string();
        assert!(err.contains("no-such-arm") && err.contains("ur3-report"), "{err}");
    }
}
