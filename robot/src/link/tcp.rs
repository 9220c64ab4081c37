//! A TCP link (Ethernet Hokuyos listen on port 10940; the twin's virtual devices on
//! loopback).

use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use super::{Transport, is_timeout};

/// How long connecting may take.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(2);

/// A TCP connection to a device.
#[derive(Debug)]
pub struct TcpTransport {
    address: SocketAddr,
    stream: TcpStream,
}

impl TcpTransport {
    /// Connects to `address`.
    pub fn connect(address: SocketAddr) -> io::Result<Self> {
        let stream = open(address)?;
        Ok(Self { address, stream })
    }
}

fn open(address: SocketAddr) -> io::Result<TcpStream> {
    let stream = TcpStream::connect_timeout(&address, CONNECT_TIMEOUT)?;
    stream.set_nodelay(true)?;
    Ok(stream)
}

impl Transport for TcpTransport {
    fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.stream.write_all(bytes)
    }

    fn read_timeout(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<usize> {
        self.stream
            .set_read_timeout(Some(timeout.max(Duration::from_millis(1))))?;
        match self.stream.read(buf) {
            Ok(0) => Err(io::Error::new(
                io::ErrorKind::ConnectionAborted,
                format!("{} closed the connection", self.describe()),
            )),
            Ok(n) => Ok(n),
            Err(err) if is_timeout(&err) => Ok(0),
            Err(err) => Err(err),
        }
    }

    fn describe(&self) -> String {
        format!("tcp {}", self.address)
    }

    fn reconnect(&mut self) -> io::Result<()> {
        self.stream = open(self.address)?;
        Ok(())
    }
}
