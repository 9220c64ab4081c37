//! The URG-04LX's side of one session, timed as the device is: a request is answered at
//! once (a single scan once its sweep is over), and a stream's scans come one per scan
//! period of robot time from the next rotation on, each once its sweep is over. The device
//! does not queue scans for a host that does not take them: a scan due while the link
//! still holds unsent bytes is dropped (the next one's stamp shows the gap).

use std::collections::VecDeque;
use std::time::Instant;

use crawler_robot::devices::{Clock, ScanGeometry};
use crawler_sim::hw::UrgDevice;

use super::twin_devices::{Inner, SharedTwin, TwinUrg};

/// Bytes to send once the wall clock reaches `release`.
#[derive(Debug)]
struct Outgoing {
    release: Instant,
    bytes: Vec<u8>,
    /// A stream's scan (dropped when the host lags, or when the stream stops).
    frame: bool,
}

/// One client's URG-04LX.
#[derive(Debug)]
pub struct UrgSession {
    device: UrgDevice,
    /// Request bytes not yet ending a line.
    pending: Vec<u8>,
    queue: VecDeque<Outgoing>,
    /// Stream scans dropped because the host had not taken the previous ones.
    dropped_frames: usize,
}

impl UrgSession {
    /// A device just plugged in.
    pub fn new() -> Self {
        Self {
            device: UrgDevice::new(ScanGeometry::URG_04LX),
            pending: Vec::new(),
            queue: VecDeque::new(),
            dropped_frames: 0,
        }
    }

    /// Stream scans dropped so far because the host did not take them in time.
    pub fn dropped_frames(&self) -> usize {
        self.dropped_frames
    }

    /// Answers every whole request line in `bytes` (with what came before). A reply that
    /// took robot time (a single scan) is released when the wall clock reaches it; every
    /// other at once. Starting a stream holds the twin's clock at the next rotation.
    pub fn receive(&mut self, bytes: &[u8], twin: &SharedTwin) {
        self.pending.extend_from_slice(bytes);
        while let Some(end) = self.pending.iter().position(|&b| b == b'\n' || b == b'\r') {
            let line: Vec<u8> = self.pending.drain(..=end).take(end).collect();
            let starts_stream = line.starts_with(b"MD") || line.starts_with(b"MS");
            let (reply, took_until) = {
                let mut locked = twin.lock();
                // The request is answered as of its arrival (a failing twin is the clock
                // thread's to report).
                let at = twin
                    .catch_up(&mut locked)
                    .unwrap_or_else(|_| locked.backend.now());
                let before = locked.backend.now();
                let reply = self
                    .device
                    .handle_line(&line, &mut TwinUrg(&mut locked.backend, at));
                let after = locked.backend.now();
                if !self.device.streaming() {
                    locked.stream_hold = None;
                } else if starts_stream {
                    // The first scan is the next rotation's, whole.
                    locked.stream_hold = Some(locked.backend.lrf().next_scan_start(after));
                }
                log_truths(&mut locked);
                (reply, (after > before).then_some(after))
            };
            if !self.device.streaming() {
                self.queue.retain(|outgoing| !outgoing.frame);
            }
            if !reply.is_empty() {
                self.queue.push_back(Outgoing {
                    release: took_until.map_or_else(Instant::now, |t| twin.wall_at(t)),
                    bytes: reply,
                    frame: false,
                });
            }
        }
    }

    /// Takes the stream's next scan once the twin's clock has reached its start (and the
    /// previous one is out), then holds the clock at the start of the one after.
    pub fn poll(&mut self, twin: &SharedTwin) {
        if !self.device.streaming() || self.queue.iter().any(|outgoing| outgoing.frame) {
            return;
        }
        let taken = {
            let mut locked = twin.lock();
            let Some(hold) = locked.stream_hold else {
                return;
            };
            let step = locked.backend.world().time_step();
            if locked.backend.now() + step < hold {
                return;
            }
            let now = locked.backend.now();
            let frame = self
                .device
                .stream_frame(&mut TwinUrg(&mut locked.backend, now));
            let after = locked.backend.now();
            locked.stream_hold = self
                .device
                .streaming()
                .then(|| locked.backend.lrf().next_scan_start(after));
            log_truths(&mut locked);
            frame.map(|bytes| (bytes, after))
        };
        if let Some((bytes, after)) = taken {
            self.queue.push_back(Outgoing {
                release: twin.wall_at(after),
                bytes,
                frame: true,
            });
        }
    }

    /// When the next queued reply is due, if one is queued.
    pub fn next_release(&self) -> Option<Instant> {
        self.queue.front().map(|outgoing| outgoing.release)
    }

    /// The bytes due by now, in order. A scan due while the link holds `unsent` bytes is
    /// dropped.
    pub fn due(&mut self, unsent: usize) -> Vec<u8> {
        let now = Instant::now();
        let mut out = Vec::new();
        while let Some(outgoing) = self.queue.pop_front() {
            if outgoing.release > now {
                self.queue.push_front(outgoing);
                break;
            }
            if outgoing.frame && unsent > 0 {
                self.dropped_frames += 1;
                continue;
            }
            out.extend(outgoing.bytes);
        }
        out
    }
}

impl Default for UrgSession {
    fn default() -> Self {
        Self::new()
    }
}

fn log_truths(twin: &mut Inner) {
    if let Err(err) = twin.log_new_truths() {
        eprintln!("urg: writing the truth log: {err}");
    }
}
