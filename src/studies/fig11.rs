//! Fig. 11: the centre camera against the offset camera over object depth (0.5–3·d_min): clipping and aliasing below d_min.
//!
//! Not built yet.
