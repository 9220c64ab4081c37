//! What the status codes of a SCIP 2.0 reply mean.

/// The meaning of status `code` in a reply to `command` (SCIP 2.0, URG-04LX).
pub fn status_meaning(command: &str, code: &str) -> &'static str {
    let prefix = command.get(..2).unwrap_or(command);
    match (prefix, code) {
        (_, "00") => "ok",
        ("MD" | "MS", "99") => "scan data follows",
        ("BM", "01") => "the laser is malfunctioning",
        ("BM", "02") => "the laser is already on",
        ("GD" | "GS" | "MD" | "MS", "10") => "the laser is off (send BM first)",
        ("GD" | "GS" | "MD" | "MS", "01") => "the start step is not a number",
        ("GD" | "GS" | "MD" | "MS", "02") => "the end step is not a number",
        ("GD" | "GS" | "MD" | "MS", "03") => "the cluster count is not a number",
        ("GD" | "GS" | "MD" | "MS", "04") => "the end step is out of range",
        ("GD" | "GS" | "MD" | "MS", "05") => "the end step is before the start step",
        ("MD" | "MS", "06") => "the scan interval is not a number",
        ("MD" | "MS", "07") => "the number of scans is not a number",
        ("TM", "01") => "invalid control code",
        ("TM", "02") => "time adjust mode is already on",
        ("TM", "03") => "time adjust mode is already off",
        ("TM", "04") => "time adjust mode is off",
        (_, "0D" | "0E") => "undefined command",
        (_, "0F") => "the command is too long",
        (_, "0G") => "the tag is too long",
        (_, "0H") => "the tag has characters outside [A-Za-z0-9 ._+@]",
        (_, "0L") => "the sensor is in a state that rejects the command",
        _ => "an undocumented status",
    }
}
