//! Byte links to devices: the [`Transport`] the drivers speak through, over a serial port
//! (USB CDC-ACM, Bluetooth SPP via rfcomm, RS-232) or a TCP socket.

#[cfg(feature = "host")]
mod serial;
mod tcp;

use std::io;
use std::time::Duration;

#[cfg(feature = "host")]
pub use serial::SerialTransport;
pub use tcp::TcpTransport;

/// A bidirectional byte link with read timeouts.
pub trait Transport: Send {
    /// Writes all of `bytes`.
    fn write_all(&mut self, bytes: &[u8]) -> io::Result<()>;

    /// Reads what arrives within `timeout` into `buf`: the number of bytes, 0 if nothing
    /// came in time. An error if the link is gone.
    fn read_timeout(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<usize>;

    /// Where the link goes, for messages (`/dev/ttyACM0`, `tcp 127.0.0.1:10940`).
    fn describe(&self) -> String;

    /// Opens the link again after it dropped.
    fn reconnect(&mut self) -> io::Result<()>;
}

/// Whether `err` means nothing arrived in time rather than a broken link.
pub(crate) fn is_timeout(err: &io::Error) -> bool {
    matches!(
        err.kind(),
        io::ErrorKind::TimedOut | io::ErrorKind::WouldBlock | io::ErrorKind::Interrupted
    )
}

impl Transport for Box<dyn Transport> {
    fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        (**self).write_all(bytes)
    }

    fn read_timeout(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<usize> {
        (**self).read_timeout(buf, timeout)
    }

    fn describe(&self) -> String {
        (**self).describe()
    }

    fn reconnect(&mut self) -> io::Result<()> {
        (**self).reconnect()
    }
}
