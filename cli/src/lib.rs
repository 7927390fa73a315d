//! salt-cli: the tools around the library — `salt bench` (speed against
//! accuracy, the `noise` crate as a peer, charts), `salt stability` (where
//! each method fails) and their plotting. The `salt` binary (`main.rs`,
//! one module per verb under `verbs/`) is built on it and on
//! `salt-runtime`; an application that embeds Salt needs neither.

pub mod bench;
mod plot;
pub mod stability;

use salt_runtime::rib::render::SceneError;

/// A scene's error as the command shows it: the diagnostic at its place
/// in a shader, or an `error:` line.
pub fn scene_error(e: SceneError) -> String {
    match &e {
        SceneError::Run { error, rendered } if error.diagnostic().is_some() => rendered.clone(),
        _ => format!("error: {e}"),
    }
}
