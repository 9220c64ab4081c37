//! Arbitrary bytes into the MCU frame reader and decoders (the drivers' and the emulated
//! MCUs' side). None may panic; a decoded frame survives encoding and decoding again.
#![no_main]

use crawler_robot::mcu::{Frame, FrameReader, Request, Response};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut reader = FrameReader::new();
    for line in reader.push(data) {
        let Ok(frame) = Frame::decode(&line) else { continue };
        let encoded = frame.encode();
        let again = Frame::decode(&encoded[..encoded.len() - 1]).expect("an encoded frame decodes");
        assert_eq!(again, frame);
        if let Ok(request) = Request::from_frame(&frame) {
            let _ = request.to_frame(frame.seq).encode();
        }
        if let Ok(reply) = Response::from_frame(&frame) {
            let _ = reply.to_frame(frame.seq).encode();
        }
    }
});
