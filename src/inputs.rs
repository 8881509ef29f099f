//! Inputs as a user names them: a design by built-in name or TOML file, a scene by built-in
//! name or OBJ file, the initial phases by name. The command line and the Python package
//! both read their inputs here, so a name means the same thing in either and is refused
//! with the same words.

use std::path::Path;

use crate::cgh::PhaseModel;
use crate::display::{Design, DesignSpec, InputError};
use crate::scene::{self, Scene, SceneError, SceneParams};

/// The design spec `name_or_path` names: a built-in design (`prototype`, ...) or a TOML
/// design file, whose name defaults to the file's stem.
pub fn design_spec(name_or_path: &str) -> Result<DesignSpec, InputError> {
    if let Some(spec) = DesignSpec::builtin(name_or_path) {
        return Ok(spec);
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        return Err(InputError::new(
            "design",
            format!(
                "'{name_or_path}' is neither a file nor a built-in design ({})",
                DesignSpec::BUILTINS.join(", ")
            ),
        ));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::new("design", format!("reading {}: {e}", path.display())))?;
    if text.trim().is_empty() {
        return Err(InputError::new(
            "design",
            format!(
                "{} is empty; a design file sets at least pitch_um and resolution (see designs/)",
                path.display()
            ),
        ));
    }
    let mut spec = DesignSpec::from_toml(&text)
        .map_err(|e| InputError::new("design", format!("{}: {e}", path.display())))?;
    if spec.name.is_none() {
        spec.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    }
    Ok(spec)
}

/// Why a named scene could not be had.
#[derive(Debug, thiserror::Error)]
pub enum SceneInputError {
    /// Neither a built-in scene nor an existing file.
    #[error("scene: '{0}' is neither a built-in scene ({names}) nor a file", names = scene::BUILTIN_NAMES.join(", "))]
    Unknown(String),
    /// The scene library refused it (an OBJ file that does not parse, ...).
    #[error(transparent)]
    Scene(#[from] SceneError),
}

/// The scene `name_or_path` names for `design`: a built-in scene (made for the design's
/// viewing volume) or an OBJ file; with `fit`, scaled and placed to fill the volume.
pub fn scene(name_or_path: &str, fit: bool, design: &Design) -> Result<Scene, SceneInputError> {
    let params = SceneParams::for_design(design);
    let loaded = if scene::BUILTIN_NAMES.contains(&name_or_path) {
        scene::builtin(name_or_path, &params)?
    } else {
        let path = Path::new(name_or_path);
        if !path.exists() {
            return Err(SceneInputError::Unknown(name_or_path.into()));
        }
        let mesh = scene::load_obj(path)?;
        Scene {
            points: Vec::new(),
            name: path
                .file_stem()
                .map_or("obj".into(), |s| s.to_string_lossy().into_owned()),
            meshes: vec![mesh],
        }
    };
    Ok(if fit {
        scene::fit(&loaded, &params)
    } else {
        loaded
    })
}

/// The names [`phases`] takes.
pub const PHASE_NAMES: [&str; 3] = ["random", "smooth", "zero"];

/// The initial phases `name` names, seeded by `seed`: random (independent per surface point),
/// smooth (a seeded slowly varying phase over the surface) or zero.
pub fn phases(name: &str, seed: u64) -> Result<PhaseModel, InputError> {
    Ok(match name {
        "random" => PhaseModel::Random { seed },
        "zero" => PhaseModel::Zero,
        "smooth" => PhaseModel::Smooth { seed },
        other => {
            return Err(InputError::new(
                "phases",
                format!("'{other}' is not random, smooth or zero"),
            ));
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_refused_by_field() {
        let e = design_spec("no-such-design").unwrap_err();
        assert_eq!(e.field, "design");
        assert!(e.reason.contains("prototype"), "{e}");
        let e = phases("speckle", 1).unwrap_err();
        assert_eq!(e.field, "phases");
        let design = Design::from_spec(&DesignSpec::prototype()).unwrap();
        let e = scene("no-such-scene", false, &design).unwrap_err();
        assert!(e.to_string().starts_with("scene: 'no-such-scene'"), "{e}");
    }

    #[test]
    fn a_design_file_takes_its_stem_as_name() {
        let dir = std::env::temp_dir().join(format!("holodesign-inputs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("tiny.toml");
        std::fs::write(&path, "pitch_um = 8\nresolution = \"160x120\"\n").unwrap();
        let spec = design_spec(path.to_str().unwrap()).unwrap();
        assert_eq!(spec.name.as_deref(), Some("tiny"));
        assert_eq!(spec.pitch_um, Some(8.0));
        std::fs::write(&path, "  \n").unwrap();
        assert!(
            design_spec(path.to_str().unwrap())
                .unwrap_err()
                .reason
                .contains("is empty")
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
