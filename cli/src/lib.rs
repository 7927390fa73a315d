//! salt-cli: the tools around the library — `salt bench` (speed against
//! accuracy, the `noise` crate as a peer, charts), `salt stability` (where
//! each method fails) and their plotting. The `salt` binary (`main.rs`,
//! one module per verb under `verbs/`) is built on it and on
//! `salt-runtime`; an application that embeds Salt needs neither.

pub mod bench;
mod plot;
pub mod stability;
