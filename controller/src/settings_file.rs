//! A `--settings` file read from disk: its own error type, since an I/O error can be neither
//! cloned nor compared as [`ControllerError`] is.

use std::path::{Path, PathBuf};

use crate::error::ControllerError;
use crate::settings::DnfSettings;

/// Why a settings file could not be had.
#[derive(Debug, thiserror::Error)]
pub enum SettingsFileError {
    /// The file cannot be read.
    #[error("cannot read settings file {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The file holds no usable settings (its message names the file).
    #[error(transparent)]
    Settings(#[from] ControllerError),
}

impl DnfSettings {
    /// Reads and checks a settings file (missing keys keep their defaults); errors name it.
    pub fn load(path: &Path) -> Result<Self, SettingsFileError> {
        let text = std::fs::read_to_string(path).map_err(|source| SettingsFileError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Self::from_toml(&text, &path.display().to_string())?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_file() {
        let missing = DnfSettings::load(Path::new("/no/such/settings.toml")).unwrap_err();
        assert!(matches!(missing, SettingsFileError::Read { .. }));
        assert!(missing.to_string().contains("/no/such/settings.toml"));
        let dir = std::env::temp_dir().join(format!("dnf-settings-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let file = dir.join("bad.toml");
        std::fs::write(&file, "dt = -5.0\n").expect("write");
        let bad = DnfSettings::load(&file).unwrap_err().to_string();
        assert!(bad.contains("bad.toml") && bad.contains("dt"), "{bad}");
        std::fs::write(&file, "noise = false\n").expect("write");
        assert!(!DnfSettings::load(&file).expect("settings").noise);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
