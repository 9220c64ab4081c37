//! The MCU codec: frames round-trip, every corruption is caught, garbage is skipped.

use super::*;

#[test]
fn crc16_is_ccitt_false() {
    // The standard check value of CRC-16/CCITT-FALSE.
    assert_eq!(crc16(b"123456789"), 0x29B1);
}

#[test]
fn requests_and_replies_round_trip() {
    let requests = [
        Request::SetTracks {
            left_mmps: 200,
            right_mmps: -150,
        },
        Request::ReadEncoders,
        Request::ReadAccel,
        Request::SetServos {
            mdeg: [10_500, -170_000, 0],
        },
        Request::ReadServos,
        Request::Status,
    ];
    for (seq, request) in (250_u8..).zip(requests) {
        let bytes = request.to_frame(seq).encode();
        assert_eq!(bytes.last(), Some(&b'\n'));
        let frame = Frame::decode(&bytes[..bytes.len() - 1]).expect("decodes");
        assert_eq!(frame.seq, seq);
        assert_eq!(Request::from_frame(&frame).expect("a request"), request);
    }
    let replies = [
        Response::Ack,
        Response::Nak {
            code: "RANGE".into(),
            reason: "left 9000 mm/s over 2000".into(),
        },
        Response::Encoders {
            left: -5,
            right: i32::MAX,
            ms: 123,
        },
        Response::Accel {
            mmps2: [1, -2, 9810],
            ms: 7,
        },
        Response::Servos {
            mdeg: [1, 2, 3],
            ms: 8,
        },
        Response::Status {
            watchdog_stopped: true,
            frames_ok: 10,
            frames_bad: 2,
            ms: 9,
        },
    ];
    for reply in replies {
        let bytes = reply.to_frame(3).encode();
        let frame = Frame::decode(&bytes[..bytes.len() - 1]).expect("decodes");
        assert_eq!(Response::from_frame(&frame).expect("a reply"), reply);
    }
    assert_eq!(
        String::from_utf8(Request::ReadEncoders.to_frame(7).encode()).expect("ascii"),
        format!("$7,ENC*{:04X}\n", crc16(b"7,ENC"))
    );
}

#[test]
fn every_single_bit_flip_is_caught() {
    let bytes = Request::SetTracks {
        left_mmps: 200,
        right_mmps: 200,
    }
    .to_frame(42)
    .encode();
    let line = &bytes[..bytes.len() - 1];
    for index in 0..line.len() {
        for bit in 0..8 {
            let mut corrupted = line.to_vec();
            corrupted[index] ^= 1 << bit;
            if let Ok(frame) = Frame::decode(&corrupted) {
                panic!("byte {index} bit {bit} flipped still decodes: {frame:?}");
            }
        }
    }
}

#[test]
fn the_reader_skips_garbage_and_cut_frames() {
    let mut reader = FrameReader::new();
    let good = Request::Status.to_frame(1).encode();
    let mut stream = b"\x00\xffnoise$12,TR".to_vec();
    stream.extend(&good);
    stream.extend(b"$");
    stream.extend(vec![b'x'; 200]);
    stream.extend(b"\n");
    stream.extend(&good);
    let lines = reader.push(&stream);
    assert_eq!(lines.len(), 2, "{lines:?}");
    for line in lines {
        assert_eq!(
            Request::from_frame(&Frame::decode(&line).expect("good")).expect("ok"),
            Request::Status
        );
    }
    assert!(reader.dropped_bytes() > 200);
}

#[test]
fn malformed_and_unknown_frames_are_typed_errors() {
    let seq_300 = format!("$300,ENC*{:04X}", crc16(b"300,ENC"));
    for bad in [
        &b"12,ENC*0000"[..],
        b"$12,ENC",
        b"$12,ENC*12G4",
        seq_300.as_bytes(),
        b"$",
    ] {
        assert!(
            matches!(Frame::decode(bad), Err(McuError::Malformed { .. })),
            "{:?}",
            String::from_utf8_lossy(bad)
        );
    }
    let sanitised = Response::Nak {
        code: "ARGS".into(),
        reason: "a, b*c".into(),
    }
    .to_frame(1);
    assert_eq!(
        sanitised.fields[2], "a  b c",
        "a reason cannot break the frame"
    );
    let frame = Frame {
        seq: 1,
        fields: vec!["TRK".into(), "fast".into(), "1".into()],
    };
    assert!(matches!(
        Request::from_frame(&frame),
        Err(McuError::Unknown { .. })
    ));
    let frame = Frame {
        seq: 1,
        fields: vec!["FLY".into()],
    };
    assert!(matches!(
        Request::from_frame(&frame),
        Err(McuError::Unknown { .. })
    ));
}
