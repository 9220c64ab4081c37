//! Arbitrary bytes into the SCIP reply path the URG driver uses: the block reader, the
//! reply checks, the scan and info decoders. None may panic, and a decoded scan must have
//! exactly the requested length.
#![no_main]

use crawler_robot::scip::{Reply, ReplyReader, ScanRequest, decode_scan, parse_info, sensor_geometry};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut reader = ReplyReader::new();
    // Feed in two pieces, as a link delivers bytes.
    let (a, b) = data.split_at(data.len() / 2);
    reader.push(a);
    let mut blocks = Vec::new();
    while let Some(block) = reader.next_block() {
        blocks.push(block);
    }
    reader.push(b);
    while let Some(block) = reader.next_block() {
        blocks.push(block);
    }
    let requests = [
        ScanRequest::single(44, 725),
        ScanRequest { cluster: 3, three_char: false, ..ScanRequest::single(0, 9) },
    ];
    for block in blocks {
        let Ok(reply) = Reply::from_lines(block) else { continue };
        let _ = reply.status();
        let _ = reply.expect_status(&["00", "99"]);
        for request in &requests {
            if let Ok(scan) = decode_scan(&reply, request) {
                assert_eq!(scan.values.len(), request.value_count());
            }
        }
        if let Ok(info) = parse_info(&reply) {
            let _ = sensor_geometry(&info);
        }
    }
});
