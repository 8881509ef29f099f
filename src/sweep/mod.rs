//! Sweeps over the design space: a spec ([`spec`]) expands into points, each point is
//! evaluated by the analytic model ([`run`]) into a CSV row ([`table`]), and the rows become
//! charts ([`charts`]). Files, progress and parallelism are the command line's
//! (`src/cli/sweep.rs`); this module only turns values into values.

pub mod charts;
pub mod run;
pub mod spec;
pub mod table;

pub use spec::{Plan, SweepSpec, ValidateSpec, Validation};
pub use table::Row;
