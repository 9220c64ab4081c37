//! The twin's devices as the real robot's hardware presents them: the URG-04LX answering
//! SCIP 2.0 as a real one does. Pure protocol state machines over bytes; the server that
//! puts them on pseudo-terminals or TCP lives in the `twin` program.

mod urg_device;

pub use urg_device::{ScanSource, UrgDevice};

#[cfg(test)]
mod tests;
