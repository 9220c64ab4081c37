//! A pseudo-terminal for a virtual device: the server holds the master; clients open the
//! slave's path (`/dev/pts/N`) as they would `/dev/ttyACM0`. The slave is set raw and the
//! server keeps a slave descriptor open, so a client closing it does not turn reads on
//! the master into EIO.

use std::fs::File;
use std::io::{self, Read, Write};
use std::os::fd::OwnedFd;
use std::path::PathBuf;

use nix::fcntl::{FcntlArg, OFlag, fcntl};
use nix::pty::openpty;
use nix::sys::termios::{SetArg, cfmakeraw, tcgetattr, tcsetattr};

/// An open pseudo-terminal pair.
#[derive(Debug)]
pub struct Pty {
    master: File,
    _slave: OwnedFd,
    /// The slave's path, for clients.
    pub path: PathBuf,
}

impl Pty {
    /// Opens a raw pseudo-terminal with a non-blocking master.
    pub fn open() -> io::Result<Self> {
        let failed =
            |what: &'static str| move |err: nix::Error| io::Error::other(format!("{what}: {err}"));
        let pair = openpty(None, None).map_err(failed("opening a pseudo-terminal"))?;
        let mut termios =
            tcgetattr(&pair.slave).map_err(failed("reading its terminal settings"))?;
        cfmakeraw(&mut termios);
        tcsetattr(&pair.slave, SetArg::TCSANOW, &termios).map_err(failed("setting it raw"))?;
        let path = nix::unistd::ttyname(&pair.slave).map_err(failed("naming its slave"))?;
        fcntl(&pair.master, FcntlArg::F_SETFL(OFlag::O_NONBLOCK))
            .map_err(failed("making it non-blocking"))?;
        Ok(Self {
            master: File::from(pair.master),
            _slave: pair.slave,
            path,
        })
    }
}

impl Pty {
    /// The master's descriptor, to wait on.
    pub fn master_fd(&self) -> std::os::fd::BorrowedFd<'_> {
        std::os::fd::AsFd::as_fd(&self.master)
    }
}

impl Read for Pty {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        match self.master.read(buf) {
            // Nothing yet reads as "would block"; keep the session alive.
            Ok(0) => Err(io::Error::from(io::ErrorKind::WouldBlock)),
            other => other,
        }
    }
}

/// Writes without waiting: a full terminal buffer is "would block", and the session keeps
/// what it could not write.
impl Write for Pty {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.master.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.master.flush()
    }
}
