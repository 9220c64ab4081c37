//! The sensor's clock on the host's time base: the URG-04LX stamps each scan with its own
//! 24-bit millisecond counter, which starts anywhere, wraps every 4 h 40 min and runs off
//! the host's clock by its crystal's error. As the field does it (hokuyo_node's
//! `calibrate_time`, urg_node's `synchronize_time`, urg_stamped): a bracketed calibration
//! in time-adjust mode at connect fixes the offset (the `TM1` answer with the shortest round
//! trip, placed at the middle of it), and the scans' (stamp, arrival) pairs give the drift
//! as the slope of their lower envelope (arrival minus stamp is the offset plus a delay
//! that is never shorter than the sweep and the transfer, so its minima follow the drift).

use std::collections::VecDeque;

use crate::time::Timestamp;

use super::delay_floor;

/// The counter wraps at this, ms.
const WRAP_MS: i64 = 1 << 24;
/// Scans whose (stamp, arrival) pairs the drift is fitted to: five minutes at 10 Hz. Over a
/// jittery link (25 ms of Bluetooth poll waits, on 1 ms stamps) a minute of scans finds a
/// 50 ppm drift only to about 20 ppm; five, to a few.
const WINDOW: usize = 3000;
/// The drift is fitted once the pairs span this much device time, ms (before, it is 0): a
/// minute. The floor of the delays moves with the host's load as well as with the drift,
/// and over shorter spans the two do not part (a corridor run through the drivers, 36 s,
/// beside other runs: a fit found -11 ppm for a true 0).
const MIN_SPAN_MS: f64 = 60_000.0;
/// Largest drift believed, parts per million: quartz is tens; beyond, the fit follows a
/// change in the link's delay, not the crystal.
const MAX_DRIFT_PPM: f64 = 500.0;
/// A fitted drift is taken only when its standard error is under this, ppm: the scatter of
/// the blocks' least delays about the fitted floor over the blocks' spread in device time.
/// Over a jittery link (Bluetooth's poll waits) a short run's blocks do not pin the floor
/// down; while the host is loaded, some blocks' floors rise and scatter; in either case a
/// drift fitted from them is worse than the last one taken.
const MAX_DRIFT_UNCERTAINTY_PPM: f64 = 10.0;

/// One `TM1` exchange: host time before the request, the device's answer, host time after
/// the reply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeExchange {
    /// Host time the request was written.
    pub sent: Timestamp,
    /// The device's counter in the reply, ms.
    pub device_ms: u32,
    /// Host time the reply was read.
    pub received: Timestamp,
}

/// The device counter unwrapped past its 24-bit wraps.
#[derive(Debug, Clone, Copy, Default)]
struct Unwrapped {
    last: Option<(u32, i64)>,
}

impl Unwrapped {
    /// `raw` as a count that keeps growing across wraps: the nearest to the last one.
    fn next(&mut self, raw: u32) -> i64 {
        let value = match self.last {
            None => i64::from(raw),
            Some((last_raw, last)) => {
                let mut delta = (i64::from(raw) - i64::from(last_raw)).rem_euclid(WRAP_MS);
                if delta > WRAP_MS / 2 {
                    delta -= WRAP_MS;
                }
                last + delta
            }
        };
        self.last = Some((raw, value));
        value
    }
}

/// The host time of device counter readings.
#[derive(Debug, Clone, Default)]
pub struct DeviceClockSync {
    unwrapped: Unwrapped,
    /// A device time (unwrapped) and the host time it was, ms.
    anchor: Option<(i64, f64)>,
    /// Recent scans: device time (unwrapped) and arrival minus device time, ms.
    pairs: VecDeque<(f64, f64)>,
    /// Host time per device time, minus 1: the slope of arrival minus device time.
    slope: f64,
    /// Calibrations that found the counter restarted.
    restarts: u64,
}

impl DeviceClockSync {
    /// A sync with nothing known yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Anchors the offset on the exchanges, bracketed: each says the counter read
    /// `device_ms` (it counts whole milliseconds, so it was between that and the next)
    /// at some host time between the request's writing and the reply's reading; the
    /// offsets all of them allow form an interval, narrowed at one end by the exchange that
    /// waited least on the way out and at the other by the one that waited least on the way
    /// back, and its middle is taken. Should the brackets not meet (a counter that jumped),
    /// the exchange with the shortest round trip is taken alone, read at its middle. A
    /// counter that does not continue the one calibrated before (restarted) starts the
    /// scans' pairs afresh. Returns the shortest round trip, ms; `None` for no exchange.
    pub fn calibrate(&mut self, exchanges: &[TimeExchange]) -> Option<f64> {
        let mut unwrapped = self.unwrapped;
        let (anchor, round_trip_ms) = bracket(&mut unwrapped, exchanges)?;
        match self.anchor {
            Some(before) if !self.same_counter(before, anchor) => {
                // The counter restarted (a power cycle, `RS`), or this is another sensor:
                // the scans so far are on another time base. The crystal's drift stays.
                let mut fresh = Unwrapped::default();
                let (anchor, _) = bracket(&mut fresh, exchanges)?;
                self.unwrapped = fresh;
                self.anchor = Some(anchor);
                self.pairs.clear();
                self.restarts += 1;
            }
            _ => {
                self.unwrapped = unwrapped;
                self.anchor = Some(anchor);
            }
        }
        Some(round_trip_ms)
    }

    /// Whether a new calibration's `anchor` continues the counter of the one `before`: its
    /// host time is where the model so far puts it, within 50 ms and the largest drift
    /// believed over the time between.
    fn same_counter(&self, before: (i64, f64), anchor: (i64, f64)) -> bool {
        let predicted_ms = before.1 + (anchor.0 - before.0) as f64 * (1.0 + self.slope);
        let tolerance_ms = 50.0 + MAX_DRIFT_PPM * 1e-6 * (anchor.1 - before.1).abs();
        (anchor.1 - predicted_ms).abs() <= tolerance_ms
    }

    /// How many calibrations found the counter restarted (or another sensor) since the
    /// first.
    pub fn counter_restarts(&self) -> u64 {
        self.restarts
    }

    /// Takes a scan stamped `device_ms` that arrived at `arrival` (host time), having
    /// left the device `sweep_ms` after its stamp at the earliest; returns step 0's host
    /// time. Without a calibration the first scan anchors the offset (as if it had come
    /// with no delay beyond the sweep).
    pub fn scan_arrived(&mut self, device_ms: u32, arrival: Timestamp, sweep_ms: f64) -> Timestamp {
        let device = self.unwrapped.next(device_ms);
        let arrival_ms = ms(arrival);
        let anchor = *self.anchor.get_or_insert((device, arrival_ms - sweep_ms));
        self.pairs
            .push_back((device as f64, arrival_ms - device as f64));
        if self.pairs.len() > WINDOW {
            self.pairs.pop_front();
        }
        if let Some((slope, uncertainty)) = drift_fit(&self.pairs)
            && uncertainty <= MAX_DRIFT_UNCERTAINTY_PPM * 1e-6
        {
            self.slope = slope;
        }
        let host_ms = anchor.1 + (device - anchor.0) as f64 * (1.0 + self.slope);
        Timestamp::from_nanos((host_ms.max(0.0) * 1e6).round() as u64)
    }

    /// How fast the device's counter runs against the host's clock, parts per million.
    pub fn drift_ppm(&self) -> f64 {
        (1.0 / (1.0 + self.slope) - 1.0) * 1e6
    }

    /// Host minus device time at the anchor, ms; `None` before any.
    pub fn offset_ms(&self) -> Option<f64> {
        self.anchor.map(|(device, host)| host - device as f64)
    }
}

fn ms(t: Timestamp) -> f64 {
    t.as_nanos() as f64 * 1e-6
}

/// The anchor (the last exchange's device time, unwrapped by `unwrapped`, and its host
/// time, ms) the exchanges give, bracketed (see [`DeviceClockSync::calibrate`]), and the
/// shortest round trip, ms; `None` for no exchange.
fn bracket(unwrapped: &mut Unwrapped, exchanges: &[TimeExchange]) -> Option<((i64, f64), f64)> {
    let best = exchanges
        .iter()
        .min_by_key(|e| e.received.saturating_since(e.sent))?;
    // Host minus device time: (lowest, highest) each exchange allows.
    let mut low = f64::NEG_INFINITY;
    let mut high = f64::INFINITY;
    let mut best_device = 0;
    let mut last_device = 0;
    for exchange in exchanges {
        let device = unwrapped.next(exchange.device_ms);
        low = low.max(ms(exchange.sent) - (device + 1) as f64);
        high = high.min(ms(exchange.received) - device as f64);
        if std::ptr::eq(exchange, best) {
            best_device = device;
        }
        last_device = device;
    }
    let offset_ms = if low <= high {
        (low + high) / 2.0
    } else {
        (ms(best.sent) + ms(best.received)) / 2.0 - best_device as f64 - 0.5
    };
    // A reading `d` was, on average, half a millisecond after the counter reached `d`.
    let anchor = (last_device, last_device as f64 + 0.5 + offset_ms);
    Some((anchor, ms(best.received) - ms(best.sent)))
}

/// The drift's fit to `pairs`: the slope of their delays' floor and its uncertainty, once
/// they span [`MIN_SPAN_MS`]; `None` before, or for a slope past any crystal's.
fn drift_fit(pairs: &VecDeque<(f64, f64)>) -> Option<(f64, f64)> {
    let (first, last) = (pairs.front()?, pairs.back()?);
    if last.0 - first.0 < MIN_SPAN_MS {
        return None;
    }
    let (slope, uncertainty) = delay_floor::floor_slope(pairs)?;
    (slope.is_finite() && slope.abs() <= MAX_DRIFT_PPM * 1e-6).then_some((slope, uncertainty))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::XorShift64;

    /// A device counter `offset_ms` ahead of the host, `drift_ppm` fast, as raw readings.
    fn device_at(host_ms: f64, offset_ms: f64, drift_ppm: f64) -> u32 {
        let device = (host_ms + offset_ms) * (1.0 + drift_ppm * 1e-6);
        (device.floor() as i64).rem_euclid(WRAP_MS) as u32
    }

    fn at(host_ms: f64) -> Timestamp {
        Timestamp::from_nanos((host_ms * 1e6) as u64)
    }

    #[test]
    fn offset_and_drift_are_recovered_across_the_wrap() {
        let mut rng = XorShift64::new(7);
        // The counter 16 777 000 ms at host time 1000 s: it wraps 216 ms later.
        let (offset_ms, drift_ppm) = (16_777_000.0 - 1_000_000.0, 80.0);
        let mut sync = DeviceClockSync::new();
        let exchanges: Vec<TimeExchange> = (0..10)
            .map(|k| {
                let sent = 1_000_000.0 - 200.0 + 20.0 * f64::from(k);
                let up = 0.3 + 2.0 * rng.uniform();
                let down = 0.3 + 2.0 * rng.uniform();
                TimeExchange {
                    sent: at(sent),
                    device_ms: device_at(sent + up, offset_ms, drift_ppm),
                    received: at(sent + up + down),
                }
            })
            .collect();
        sync.calibrate(&exchanges).expect("an exchange");
        let mut worst_ms: f64 = 0.0;
        for k in 0..700 {
            // Step 0 every 100 ms of device time; sent after the 70.8 ms sweep, the link
            // adding 2 ms and up to 20 ms more.
            let host_step0 = 1_000_000.0 + 100.0 * f64::from(k) / (1.0 + drift_ppm * 1e-6);
            let stamp = device_at(host_step0, offset_ms, drift_ppm);
            let arrival = host_step0 + 70.8 + 2.0 + 20.0 * rng.uniform().powi(3);
            let estimate = sync.scan_arrived(stamp, at(arrival), 70.8);
            // The drift is fitted once the scans span a minute.
            if k > 600 {
                worst_ms = worst_ms.max((ms(estimate) - host_step0).abs());
            }
        }
        println!(
            "drift {:.1} ppm, worst step-0 error {worst_ms:.2} ms",
            sync.drift_ppm()
        );
        assert!(
            (sync.drift_ppm() - drift_ppm).abs() < 10.0,
            "{} ppm",
            sync.drift_ppm()
        );
        assert!(worst_ms < 1.0, "step 0 placed within {worst_ms:.2} ms");
    }

    /// A scan stream over a link whose delay jitters by up to 25 ms (Bluetooth's poll
    /// waits): `count` scans every `period_ms` from a counter `drift_ppm` fast; the drift
    /// found at the end.
    fn drift_found_over_a_jittery_link(count: u32, period_ms: f64, drift_ppm: f64) -> f64 {
        let mut rng = XorShift64::new(11);
        let mut sync = DeviceClockSync::new();
        let exchanges = [TimeExchange {
            sent: at(999_998.0),
            device_ms: device_at(999_999.0, 0.0, drift_ppm),
            received: at(1_000_000.0),
        }];
        sync.calibrate(&exchanges);
        for k in 0..count {
            let host_step0 = 1_000_000.0 + period_ms * f64::from(k);
            let stamp = device_at(host_step0, 0.0, drift_ppm);
            let arrival = host_step0 + 70.8 + 186.0 + 25.0 * rng.uniform();
            sync.scan_arrived(stamp, at(arrival), 70.8);
        }
        sync.drift_ppm()
    }

    #[test]
    fn a_jittery_link_gives_no_drift_until_its_scans_pin_the_delays_floor_down() {
        // The corridor through Bluetooth: 18 scans in 36 s. Fitted, their lower envelope
        // gave drifts of -45..+100 ppm for a true 0; the floor is not known well enough.
        let short = drift_found_over_a_jittery_link(18, 2000.0, 0.0);
        assert_eq!(short, 0.0, "a short jittery run keeps the drift at 0");
        // Five minutes of 10 Hz scans sample the floor finely enough.
        let long = drift_found_over_a_jittery_link(3000, 100.0, 50.0);
        println!("five minutes over the jittery link: drift {long:.1} ppm (true 50)");
        assert!((long - 50.0).abs() < 10.0, "{long} ppm");
    }

    /// Step 0's worst error, ms, over the scans from `judged_from_s` on, of a stream of
    /// `count` scans at 10 Hz from a counter 80 ppm fast, each delayed 70.8 ms of sweep plus
    /// up to 4 ms of the host's 1 ms timer at 4x, and 4 ms more, and up to 10 ms more,
    /// while the host is loaded (robot time `loaded_s`).
    fn worst_error_with_a_loaded_stretch(
        count: u32,
        loaded_s: std::ops::Range<f64>,
        judged_from_s: f64,
    ) -> (f64, f64) {
        let mut rng = XorShift64::new(5);
        let drift_ppm = 80.0;
        let mut sync = DeviceClockSync::new();
        sync.calibrate(&[TimeExchange {
            sent: at(999_999.5),
            device_ms: device_at(1_000_000.0, 0.0, drift_ppm),
            received: at(1_000_000.5),
        }]);
        let mut worst_ms: f64 = 0.0;
        for k in 0..count {
            let host_step0 = 1_000_000.0 + 100.0 * f64::from(k) / (1.0 + drift_ppm * 1e-6);
            let since_s = (host_step0 - 1_000_000.0) * 1e-3;
            let load_ms = if loaded_s.contains(&since_s) {
                4.0 + 10.0 * rng.uniform()
            } else {
                0.0
            };
            let arrival = host_step0 + 70.8 + 4.0 * rng.uniform() + load_ms;
            let stamp = device_at(host_step0, 0.0, drift_ppm);
            let estimate = sync.scan_arrived(stamp, at(arrival), 70.8);
            if since_s >= judged_from_s {
                worst_ms = worst_ms.max((ms(estimate) - host_step0).abs());
            }
        }
        (worst_ms, sync.drift_ppm())
    }

    #[test]
    fn a_stretch_of_a_loaded_host_is_not_taken_for_drift() {
        // Loaded when the fit starts (the window's last blocks), and at the window's start.
        for loaded_s in [60.0..75.0, 0.0..15.0, 30.0..40.0] {
            let (worst_ms, drift_ppm) =
                worst_error_with_a_loaded_stretch(1000, loaded_s.clone(), 61.0);
            println!(
                "host loaded over {loaded_s:?} s: drift {drift_ppm:.1} ppm, step 0 within \
                 {worst_ms:.2} ms from 61 s on"
            );
            assert!(worst_ms < 1.0, "loaded over {loaded_s:?}: {worst_ms:.2} ms");
            assert!((drift_ppm - 80.0).abs() < 5.0, "{drift_ppm:.1} ppm");
        }
    }

    /// Ten `TM1` exchanges from host time `host_ms` on with a counter that reads `device`.
    fn exchanges_at(host_ms: f64, device: impl Fn(f64) -> u32) -> Vec<TimeExchange> {
        (0..10)
            .map(|k| {
                let sent = host_ms + 20.0 * f64::from(k);
                TimeExchange {
                    sent: at(sent),
                    device_ms: device(sent + 0.4),
                    received: at(sent + 0.8),
                }
            })
            .collect()
    }

    #[test]
    fn a_counter_restarted_between_connections_is_calibrated_afresh() {
        let mut sync = DeviceClockSync::new();
        // The first connection: 700 scans (the drift fitted), the counter 1 234 567 ms ahead
        // and 80 ppm fast.
        let first = |host: f64| device_at(host, 1_234_567.0, 80.0);
        sync.calibrate(&exchanges_at(1_000_000.0, first));
        for k in 0..700 {
            let host_step0 = 1_000_400.0 + 100.0 * f64::from(k);
            sync.scan_arrived(first(host_step0), at(host_step0 + 72.0), 70.8);
        }
        assert_eq!(sync.counter_restarts(), 0);
        // A reconnect to the same counter keeps it.
        sync.calibrate(&exchanges_at(1_080_000.0, first));
        assert_eq!(sync.counter_restarts(), 0);
        // Another sensor (or the same power-cycled): a counter from 0 at host time
        // 1 100 000 ms, 30 ppm fast.
        let second = |host: f64| device_at(host - 1_100_000.0, 0.0, 30.0);
        sync.calibrate(&exchanges_at(1_100_500.0, second));
        assert_eq!(sync.counter_restarts(), 1);
        let mut first_minute_ms: f64 = 0.0;
        let mut fitted_ms: f64 = 0.0;
        for k in 0..900 {
            let host_step0 = 1_101_000.0 + 100.0 * f64::from(k);
            let estimate = sync.scan_arrived(second(host_step0), at(host_step0 + 72.0), 70.8);
            let error_ms = (ms(estimate) - host_step0).abs();
            if k < 600 {
                first_minute_ms = first_minute_ms.max(error_ms);
            } else {
                fitted_ms = fitted_ms.max(error_ms);
            }
        }
        println!(
            "after the restart: step 0 within {first_minute_ms:.2} ms for a minute (the old \
             drift), then {fitted_ms:.2} ms; drift {:.1} ppm (true 30)",
            sync.drift_ppm()
        );
        // A minute on the first counter's 80 ppm puts step 0 3 ms off, then the drift is
        // the new counter's.
        assert!(
            first_minute_ms < 3.5,
            "{first_minute_ms:.2} ms in the first minute"
        );
        assert!(fitted_ms < 1.0, "{fitted_ms:.2} ms once fitted");
        assert!(
            (sync.drift_ppm() - 30.0).abs() < 3.0,
            "{} ppm",
            sync.drift_ppm()
        );
    }

    #[test]
    fn without_a_calibration_the_first_scan_anchors_the_offset() {
        let mut sync = DeviceClockSync::new();
        let stamp = sync.scan_arrived(5_000, at(12_000.0), 70.8);
        assert!((ms(stamp) - (12_000.0 - 70.8)).abs() < 1e-6);
        assert_eq!(sync.drift_ppm(), 0.0);
        let next = sync.scan_arrived(5_100, at(12_130.0), 70.8);
        assert!((ms(next) - (12_100.0 - 70.8)).abs() < 1e-6, "{}", ms(next));
    }
}
