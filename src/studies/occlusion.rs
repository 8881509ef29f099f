//! Hogel size against occlusion error on the occluders scene (eq. 16).
//!
//! Not built yet.
