//! Drivers of the real robot's devices, over a [`Transport`](crate::link::Transport): the
//! URG-04LX (SCIP 2.0) and the base and arm MCUs (`docs/mcu-protocol.md`). Each implements
//! the device traits the controller is written against, so the same controller runs on the
//! twin and on the robot; [`HardwareRobot`] puts them together behind [`Robot`](crate::devices::Robot).

mod arm_mcu;
mod base_mcu;
mod delay_floor;
mod exchange_clock;
mod hardware;
mod mcu_link;
mod urg;
mod urg_clock;
mod urg_error;

pub use arm_mcu::ArmMcu;
pub use base_mcu::{BaseMcu, MAX_TRACK_SPEED_MPS};
pub use exchange_clock::ExchangeClock;
pub use hardware::{HardwareRobot, HostClock};
pub use mcu_link::{McuConfig, McuLink, McuLinkError, McuStats};
pub use urg::{UrgConfig, UrgDriver, UrgStats};
pub use urg_clock::{DeviceClockSync, TimeExchange};
pub use urg_error::UrgError;
