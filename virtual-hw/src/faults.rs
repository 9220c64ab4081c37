//! Faults the virtual hardware can inject into its replies, as real links produce them:
//! dropped bytes, flipped bits, delays, and a link that drops once (and is reconnected).
//!
//! The draws are seeded and belong to the link, not to the server: each connection of each
//! device has its own [`FaultStream`], derived from the seed, the device and the
//! connection's number, and byte `n` of that connection's reply stream meets the same fate
//! (kept, lost, or one given bit flipped) in every run with that seed, however the device
//! threads interleave and however the replies are cut.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// The faults to inject.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FaultSpec {
    /// Probability that a reply byte is lost.
    pub drop_byte: f64,
    /// Probability that a reply byte has one bit flipped.
    pub flip_bit: f64,
    /// Delay before every reply.
    pub delay: Duration,
    /// Close every device's connection once, this long after the server starts.
    pub drop_link_after: Option<Duration>,
    /// Seed of the fault draws.
    pub seed: u64,
}

impl FaultSpec {
    /// An error naming a setting out of range.
    pub fn validate(&self) -> crawler_twin::Result<()> {
        for (name, p) in [
            ("--drop-byte", self.drop_byte),
            ("--flip-bit", self.flip_bit),
        ] {
            if !(0.0..=0.5).contains(&p) {
                return Err(crawler_twin::Error::setting(
                    name,
                    format!("{p} must be a probability in [0, 0.5]"),
                ));
            }
        }
        if self.delay > Duration::from_secs(5) {
            return Err(crawler_twin::Error::setting("--delay-ms", "at most 5000"));
        }
        Ok(())
    }
}

/// The faults of the whole server: the spec, and which links have been dropped already.
#[derive(Debug)]
pub struct Faults {
    spec: FaultSpec,
    link_dropped: [AtomicBool; 3],
}

impl Faults {
    /// `spec`'s faults, drawn from its seed.
    pub fn new(spec: FaultSpec) -> Self {
        Self {
            spec,
            link_dropped: Default::default(),
        }
    }

    /// The fault draws of connection `connection` (0 for the first client) of device
    /// `device` (its index: urg 0, base 1, arm 2).
    pub fn stream(&self, device: usize, connection: u64) -> FaultStream {
        let device_key =
            mix(mix(self.spec.seed ^ STREAM_DOMAIN)
                .wrapping_add(GAMMA.wrapping_mul(device as u64 + 1)));
        FaultStream {
            spec: self.spec,
            key: mix(device_key.wrapping_add(GAMMA.wrapping_mul(connection + 1))),
            position: 0,
        }
    }

    /// The key of the timing draws of `direction` (0: to the host, 1: to the device) of
    /// connection `connection` of device `device`: apart from the byte faults' keys.
    pub fn link_key(&self, device: usize, connection: u64, direction: u64) -> u64 {
        let stream = self.stream(device, connection);
        mix(mix(stream.key ^ LINK_DOMAIN).wrapping_add(GAMMA.wrapping_mul(direction + 1)))
    }

    /// Whether device `index`'s link is to be dropped now (once, after the set time).
    pub fn drop_link_now(&self, index: usize, since_start: Duration) -> bool {
        match self.spec.drop_link_after {
            Some(after) if since_start >= after => self
                .link_dropped
                .get(index)
                .is_some_and(|flag| !flag.swap(true, Ordering::SeqCst)),
            _ => false,
        }
    }
}

/// One connection's faults: the fate of each byte it sends is a function of the stream's
/// key and the byte's position in it (a counter-based SplitMix64), so it owns no shared
/// state and repeats exactly.
#[derive(Debug, Clone)]
pub struct FaultStream {
    spec: FaultSpec,
    key: u64,
    /// Reply bytes handed to [`deliver`](Self::deliver) so far.
    position: u64,
}

/// What the link does to one byte.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ByteFate {
    Kept,
    Lost,
    /// Delivered with this bit (0..8) flipped.
    Flipped(u8),
}

impl FaultStream {
    /// `reply` as the faulty link delivers it, after the delay.
    pub fn deliver(&mut self, reply: Vec<u8>) -> Vec<u8> {
        if !self.spec.delay.is_zero() {
            std::thread::sleep(self.spec.delay);
        }
        let start = self.position;
        self.position += reply.len() as u64;
        if self.spec.drop_byte == 0.0 && self.spec.flip_bit == 0.0 {
            return reply;
        }
        (start..)
            .zip(reply)
            .filter_map(|(position, byte)| match self.fate(position) {
                ByteFate::Kept => Some(byte),
                ByteFate::Lost => None,
                ByteFate::Flipped(bit) => Some(byte ^ (1 << bit)),
            })
            .collect()
    }

    /// The fate of the byte at `position`: two draws of its own, one for the loss, one for
    /// the flip (its top 53 bits) and the bit (its low 3).
    fn fate(&self, position: u64) -> ByteFate {
        let draw = |k: u64| mix(self.key.wrapping_add(GAMMA.wrapping_mul(2 * position + k)));
        if unit(draw(1)) < self.spec.drop_byte {
            return ByteFate::Lost;
        }
        let flip = draw(2);
        if unit(flip) < self.spec.flip_bit {
            ByteFate::Flipped((flip & 7) as u8)
        } else {
            ByteFate::Kept
        }
    }
}

/// SplitMix64's increment (the golden ratio, 2^64 / phi).
pub(super) const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// Sets the fault streams apart from other uses of the same seed.
const STREAM_DOMAIN: u64 = 0x6661_756C_7473; // "faults"

/// Sets the links' timing draws apart from the byte faults'.
const LINK_DOMAIN: u64 = 0x6C69_6E6B; // "link"

/// SplitMix64's output function: a bijection of u64 that mixes every bit into every bit.
pub(super) fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The top 53 bits of `draw` as a number in [0, 1).
pub(super) fn unit(draw: u64) -> f64 {
    (draw >> 11) as f64 / (1_u64 << 53) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(seed: u64) -> FaultSpec {
        FaultSpec {
            drop_byte: 0.001,
            flip_bit: 0.002,
            seed,
            ..FaultSpec::default()
        }
    }

    /// 200 kB of reply bytes, as `chunk`-byte replies through `stream`.
    fn delivered(mut stream: FaultStream, chunk: usize) -> Vec<u8> {
        let sent: Vec<u8> = (0..200_000_u32).map(|i| (i % 64) as u8 + 0x30).collect();
        sent.chunks(chunk)
            .flat_map(|reply| stream.deliver(reply.to_vec()))
            .collect()
    }

    #[test]
    fn a_seed_gives_the_same_bytes_whatever_the_replies_lengths_and_the_other_links() {
        let faults = Faults::new(spec(7));
        let one = delivered(faults.stream(0, 0), 2134);
        // Another server with the same seed, its other devices' links busy in between.
        let again = Faults::new(spec(7));
        let _ = delivered(again.stream(1, 0), 40);
        let _ = delivered(again.stream(2, 0), 43);
        assert_eq!(delivered(again.stream(0, 0), 2134), one);
        assert_eq!(delivered(again.stream(0, 0), 17), one, "cut differently");
    }

    #[test]
    fn devices_connections_and_seeds_get_their_own_faults() {
        let faults = Faults::new(spec(7));
        let urg = delivered(faults.stream(0, 0), 2134);
        for (what, other) in [
            ("the base", delivered(faults.stream(1, 0), 2134)),
            (
                "the urg's next connection",
                delivered(faults.stream(0, 1), 2134),
            ),
            (
                "another seed",
                delivered(Faults::new(spec(8)).stream(0, 0), 2134),
            ),
        ] {
            assert_ne!(other, urg, "{what}");
        }
    }

    #[test]
    fn bytes_are_lost_and_flipped_at_the_set_rates() {
        let stream = Faults::new(spec(0)).stream(0, 0);
        let mut lost = 0_u32;
        let mut flipped = 0_u32;
        let mut bits = [0_u32; 8];
        for position in 0..1_000_000 {
            match stream.fate(position) {
                ByteFate::Kept => {}
                ByteFate::Lost => lost += 1,
                ByteFate::Flipped(bit) => {
                    flipped += 1;
                    bits[usize::from(bit)] += 1;
                }
            }
        }
        println!("in 1e6 bytes: {lost} lost, {flipped} flipped, per bit {bits:?}");
        // Expected 1000 and 1996 (the flip is drawn for bytes not lost); 5 sigma bounds.
        assert!((840..=1160).contains(&lost), "{lost} lost");
        assert!((1770..=2220).contains(&flipped), "{flipped} flipped");
        for (bit, &n) in bits.iter().enumerate() {
            assert!((150..=350).contains(&n), "bit {bit} flipped {n} times");
        }
    }

    #[test]
    fn without_byte_faults_the_reply_is_untouched() {
        let mut stream = Faults::new(FaultSpec::default()).stream(0, 0);
        let reply = b"GD0044072501\n00P\n".to_vec();
        assert_eq!(stream.deliver(reply.clone()), reply);
    }
}
