//! Fig. 17: sampling outside the diffraction cone (no window, no angle test) against the sliding window: aliased copies.
//!
//! Not built yet.
