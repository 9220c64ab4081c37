//! A serial link: a USB CDC-ACM device (`/dev/ttyACM0`, the URG-04LX), a Bluetooth SPP
//! link bound with rfcomm (`/dev/rfcomm0`, the MCUs), an RS-232 port, or a pseudo-terminal.

use std::io::{self, Read, Write};
use std::time::Duration;

use super::{Transport, is_timeout};

/// An open serial port.
pub struct SerialTransport {
    path: String,
    baud: u32,
    port: Box<dyn serialport::SerialPort>,
}

impl std::fmt::Debug for SerialTransport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SerialTransport")
            .field("path", &self.path)
            .field("baud", &self.baud)
            .finish_non_exhaustive()
    }
}

impl SerialTransport {
    /// Opens `path` at `baud` (8N1, no flow control; the baud rate does not matter on USB
    /// or a pseudo-terminal).
    pub fn open(path: &str, baud: u32) -> io::Result<Self> {
        Ok(Self {
            path: path.to_owned(),
            baud,
            port: open(path, baud)?,
        })
    }
}

fn open(path: &str, baud: u32) -> io::Result<Box<dyn serialport::SerialPort>> {
    serialport::new(path, baud)
        .timeout(Duration::from_millis(100))
        .open()
        .map_err(|err| io::Error::other(format!("opening {path}: {err}")))
}

impl Transport for SerialTransport {
    fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.port.write_all(bytes)?;
        self.port.flush()
    }

    fn read_timeout(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<usize> {
        self.port
            .set_timeout(timeout.max(Duration::from_millis(1)))
            .map_err(io::Error::other)?;
        match self.port.read(buf) {
            Ok(n) => Ok(n),
            Err(err) if is_timeout(&err) => Ok(0),
            Err(err) => Err(err),
        }
    }

    fn describe(&self) -> String {
        self.path.clone()
    }

    fn reconnect(&mut self) -> io::Result<()> {
        self.port = open(&self.path, self.baud)?;
        Ok(())
    }
}
