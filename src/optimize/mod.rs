//! Optimizing designs under constraints with argmin.
