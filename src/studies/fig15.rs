//! Fig. 15: elemental-image resolution (6, 18, 30, 45 px/deg): the sampling grid the eye sees.
//!
//! Not built yet.
