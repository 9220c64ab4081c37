//! The rerun SDK as the recording uses it, under one name: the recording stream, sinks and
//! blueprint of `re_sdk`, and the archetypes, components and datatypes of `re_sdk_types`
//! (what the `rerun` crate re-exports, without the rest of it).

pub use re_sdk::*;
pub use re_sdk_types::archetypes::*;
pub use re_sdk_types::components::{FillMode, Radius};
pub use re_sdk_types::datatypes::Quaternion;
pub use re_sdk_types::{components, datatypes};
