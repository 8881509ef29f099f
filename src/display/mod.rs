//! The analytic display model (paper secs. 3.1, 4, 5.1–5.2, 7.4–7.7, appendices A–C): a design,
//! validated; its metrics per wavelength; its hogel layout.

pub mod design;
pub mod error;
pub mod layout;
pub mod metrics;
pub mod optics;

pub use design::{Design, DesignSpec, EffectiveSlm, Grid, Illumination};
pub use error::InputError;
pub use layout::{Hogel, HogelLayout};
pub use metrics::{Report, WavelengthMetrics, evaluate, hogel_layout};
