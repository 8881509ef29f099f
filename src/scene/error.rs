//! Errors of the scene library: an unknown scene name, an OBJ file that cannot be read or is
//! malformed (named by file and line), a mesh whose indices or colours are inconsistent.

use std::path::PathBuf;

use super::builtin::BUILTIN_NAMES;

/// Why a scene could not be built or loaded. Every message says what to change.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// A name that is neither a built-in scene nor handled by the caller as a path.
    #[error(
        "unknown scene '{name}': the built-in scenes are {}; to load a mesh, give the path of an \
         .obj file",
        BUILTIN_NAMES.join(", ")
    )]
    UnknownScene {
        /// The name as given.
        name: String,
    },
    /// The OBJ file could not be read (it does not exist, or is not readable text).
    #[error("cannot read scene file {}: {source}; check the path", path.display())]
    Read {
        /// The path as given.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A line of an OBJ file that is not valid OBJ.
    #[error("{file}:{line}: {reason}")]
    Malformed {
        /// The file, as named to the user.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what would be right.
        reason: String,
    },
    /// An OBJ file without a single face.
    #[error(
        "{file}: no faces ({vertices} vertices): a scene needs at least one `f` line with three \
         or more vertex indices"
    )]
    Empty {
        /// The file, as named to the user.
        file: String,
        /// How many `v` lines it has.
        vertices: usize,
    },
    /// The OBJ reader refused the file for a reason the line scan did not catch.
    #[error("{file}: {reason} (OBJ reader); check that the file is a text Wavefront OBJ")]
    Obj {
        /// The file, as named to the user.
        file: String,
        /// The reader's message.
        reason: String,
    },
    /// A mesh whose triangles, vertices or colours do not fit together.
    #[error("mesh '{mesh}': {reason}")]
    InvalidMesh {
        /// The mesh's name.
        mesh: String,
        /// What is inconsistent.
        reason: String,
    },
}
