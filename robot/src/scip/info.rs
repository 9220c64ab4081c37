//! The information replies (`PP`, `VV`, `II`): `KEY:value;sum` lines, where the checksum
//! covers `KEY:value` (not the `;`), and the sensor geometry read from `PP`.

use std::collections::BTreeMap;
use std::time::Duration;

use super::{Reply, ScipError, checksum};
use crate::devices::ScanGeometry;

/// The `KEY -> value` pairs of an information reply, each line's checksum checked.
pub fn parse_info(reply: &Reply) -> Result<BTreeMap<String, String>, ScipError> {
    let mut info = BTreeMap::new();
    for (i, line) in reply.lines.iter().enumerate() {
        let malformed = || ScipError::Malformed {
            what: format!(
                "line {} of the reply to {}: {:?} is not KEY:value;sum",
                i + 3,
                reply.echo,
                String::from_utf8_lossy(line)
            ),
        };
        let [payload @ .., b';', sum] = line.as_slice() else {
            return Err(malformed());
        };
        let expected = checksum(payload);
        if expected != *sum {
            return Err(ScipError::Checksum {
                command: reply.echo.clone(),
                line: i + 3,
                expected: char::from(expected),
                found: char::from(*sum),
            });
        }
        let text = String::from_utf8_lossy(payload);
        let (key, value) = text.split_once(':').ok_or_else(malformed)?;
        info.insert(key.to_owned(), value.to_owned());
    }
    Ok(info)
}

/// An information line `KEY:value;sum` (the device side).
pub fn info_line(key: &str, value: &str) -> Vec<u8> {
    let payload = format!("{key}:{value}");
    let mut line = payload.clone().into_bytes();
    line.push(b';');
    line.push(checksum(payload.as_bytes()));
    line
}

/// The scan geometry a `PP` reply states; an error naming a missing or unreadable key.
pub fn sensor_geometry(info: &BTreeMap<String, String>) -> Result<ScanGeometry, ScipError> {
    let number = |key: &str| -> Result<u16, ScipError> {
        let text = info.get(key).ok_or_else(|| ScipError::Malformed {
            what: format!("the PP reply has no {key}"),
        })?;
        text.trim().parse().map_err(|_| ScipError::Malformed {
            what: format!("PP {key}:{text} is not a number"),
        })
    };
    let geometry = ScanGeometry {
        first_step: number("AMIN")?,
        last_step: number("AMAX")?,
        front_step: number("AFRT")?,
        steps_per_turn: number("ARES")?,
        scan_period: {
            let rpm = number("SCAN")?;
            if rpm == 0 {
                return Err(ScipError::Malformed {
                    what: "PP SCAN:0 rpm".into(),
                });
            }
            Duration::from_secs_f64(60.0 / f64::from(rpm))
        },
        min_range_mm: number("DMIN")?,
        max_range_mm: number("DMAX")?,
    };
    if geometry.first_step > geometry.last_step || geometry.steps_per_turn == 0 {
        return Err(ScipError::Malformed {
            what: format!(
                "PP steps AMIN {} AMAX {} ARES {}",
                geometry.first_step, geometry.last_step, geometry.steps_per_turn
            ),
        });
    }
    Ok(geometry)
}
