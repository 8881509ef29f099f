//! The integration tests, one binary (one link), a module per area. Unit tests sit beside
//! the code. Run one area with `cargo test --test it AREA::` (`cargo test --test it olas::`).
//! Heavy cases run on small grids or crops that keep the physics, and say so in their test.

mod cgh;
mod cli_model;
mod docs;
mod explore;
mod failures;
mod fuzz;
mod golden;
mod hostile;
mod layer;
mod lightfield;
mod metrics;
mod olas;
mod optimize;
mod paper_numbers;
mod plot;
mod propagate_cli;
mod propagation;
mod properties;
mod reconstruct;
mod reconstruct_cli;
mod reference;
mod render_cli;
mod scenes;
mod slm_cli;
mod stereogram;
mod studies;
mod sweep_cli;
mod sweep_validate;
mod twins;
mod util;
mod validate_cli;
mod validation;
