//! Whether the emulated sensors add their noise. Geometry tests want exact readings; runs
//! that stand in for the real robot want the configured noise models.

/// Which readings the emulated sensors give.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NoiseMode {
    /// Exact readings. The URG-04LX still reports integer millimetres and still reports
    /// its error codes (quantisation and the error model are the device's behaviour, not
    /// noise); the accelerometer has neither noise nor bias.
    None,
    /// The scenario's models: `[sensors.lrf]` range noise and `[sensors.accelerometer]`
    /// noise and bias, drawn from a stream seeded by the backend's seed.
    #[default]
    Default,
}
