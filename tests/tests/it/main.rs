//! The integration suites of `salt-tests`, one module per suite in one
//! test binary: one link instead of sixteen (each linked wgpu, naga and
//! Cranelift), one GPU opened for all (`salt_tests::gpu`), and fixtures
//! shared through the `salt_tests` library (matklad's "one integration
//! test binary per crate"). `cargo test -p salt-tests -- SUITE::` runs one
//! suite; the suites that drive the `salt` binary are `salt-cli`'s.

mod api;
mod conformance;
mod connection;
mod debugger;
mod derivatives;
mod diagnostics;
mod differential;
mod gallery;
mod gpu;
mod hostile;
mod images;
mod ir;
mod model;
mod mutation;
mod noise;
mod preview;
mod rays;
mod rib;
mod robustness;
