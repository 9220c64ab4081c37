//! The library's front door: load a scenario, change what a test needs (seed, noise, any
//! field), run it on the twin or through the drivers with the outputs it is to write (its
//! sinks), and get the typed report. `twin run` and `twin bench run` are thin calls into
//! this.

mod calibrate;
mod definition;
mod outcome;
mod overrides;
mod progress_sink;
mod run;
mod sink;

pub use calibrate::{CalibrationOutcome, calibrate, fit_run_calibration};
pub use definition::Experiment;
pub use outcome::{Backend, RunOutcome};
pub use overrides::{parse_setting, set_field};
pub use progress_sink::ProgressSink;
pub(crate) use sink::Sinks;
pub use sink::{RunEnd, RunSink};
