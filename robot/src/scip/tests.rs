//! The codec against the byte-level examples of Hokuyo's SCIP 2.0 specification and real
//! URG-04LX replies.

use super::*;
use crate::devices::ScanGeometry;

fn reply(bytes: &[u8]) -> Reply {
    let mut reader = ReplyReader::new();
    reader.push(bytes);
    Reply::from_lines(reader.next_block().expect("a complete block")).expect("a reply")
}

#[test]
fn checksums_match_the_specification() {
    assert_eq!(checksum(b"00"), b'P');
    assert_eq!(checksum(b"99"), b'b');
    assert_eq!(checksum(b"0E"), b'e');
    assert_eq!(
        checksum(b"DMIN:20"),
        b'4',
        "the ';' of an info line is not summed"
    );
    assert_eq!(info_line("DMIN", "20"), b"DMIN:20;4");
}

#[test]
fn encodings_match_the_specification() {
    assert_eq!(encode_value(1234, 2).expect("valid"), b"CB");
    assert_eq!(encode_value(1234, 3).expect("valid"), b"0CB");
    assert_eq!(encode_value(5432, 3).expect("valid"), b"1Dh");
    assert_eq!(encode_value(16_000_000, 4).expect("valid"), b"m2@0");
    for (text, value) in [
        (&b"CB"[..], 1234),
        (b"0CB", 1234),
        (b"1Dh", 5432),
        (b"m2@0", 16_000_000),
    ] {
        assert_eq!(decode_value(text).expect("valid"), value);
    }
    assert_eq!(
        encode_value(4096, 2),
        Err(ScipError::ValueTooLarge {
            value: 4096,
            chars: 2
        })
    );
    assert_eq!(encode_value(262_143, 3).expect("valid"), b"ooo");
    assert_eq!(
        decode_value(b"0\x7f"),
        Err(ScipError::BadCharacter { byte: 0x7f })
    );
}

#[test]
fn the_gd_example_decodes_to_its_timestamp_and_ranges() {
    let request = ScanRequest {
        start_step: 384,
        end_step: 385,
        cluster: 1,
        three_char: true,
        continuous: None,
    };
    assert_eq!(
        request.to_request().expect("valid").to_bytes(),
        b"GD0384038501\n"
    );
    let reply = reply(b"GD0384038501\n00P\n0N90W\n0CB1DhB\n\n");
    assert_eq!(reply.echo, "GD0384038501");
    assert_eq!(reply.expect_status(&["00"]).expect("valid"), "00");
    let scan = decode_scan(&reply, &request).expect("valid");
    assert_eq!(
        scan,
        ScanData {
            timestamp_ms: 123_456,
            values: vec![1234, 5432]
        }
    );
    // The device side writes the same lines.
    assert_eq!(
        encode_scan_lines(123_456, &[1234, 5432], 3),
        vec![b"0N90W".to_vec(), b"0CB1DhB".to_vec()]
    );
}

#[test]
fn a_corrupted_or_short_scan_is_an_error_never_data() {
    let request = ScanRequest::single(384, 385);
    let flipped = reply(b"GD0384038501\n00P\n0N90W\n0CB1DiB\n\n");
    assert!(matches!(
        decode_scan(&flipped, &request),
        Err(ScipError::Checksum { line: 4, .. })
    ));
    let three = ScanRequest::single(384, 386);
    let short = reply(b"GD0384038601\n00P\n0N90W\n0CB1DhB\n\n");
    assert!(matches!(
        decode_scan(&short, &three),
        Err(ScipError::WrongLength {
            expected: 3,
            found: 2,
            ..
        })
    ));
    let bad_status = reply(b"GD0384038501\n10Q\n\n");
    let err = bad_status.expect_status(&["00"]).expect_err("an error");
    assert!(err.to_string().contains("BM first"), "{err}");
}

#[test]
fn the_pp_reply_gives_the_urg_04lx_geometry() {
    let text = b"PP\n00P\nMODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);N\nDMIN:20;4\nDMAX:5600;_\n\
ARES:1024;\\\nAMIN:44;7\nAMAX:725;o\nAFRT:384;6\nSCAN:600;e\n\n";
    let info = parse_info(&reply(text)).expect("valid");
    assert_eq!(info["MODL"], "URG-04LX(Hokuyo Automatic Co.,Ltd.)");
    assert_eq!(
        sensor_geometry(&info).expect("valid"),
        ScanGeometry::URG_04LX
    );
    for (key, value) in &info {
        let line = info_line(key, value);
        assert!(
            text.windows(line.len()).any(|w| w == line.as_slice()),
            "{key}"
        );
    }
    let mut missing = info.clone();
    missing.remove("AFRT");
    assert!(
        sensor_geometry(&missing)
            .expect_err("an error")
            .to_string()
            .contains("AFRT")
    );
}

#[test]
fn the_reader_skips_stray_line_feeds_and_takes_carriage_returns() {
    let mut reader = ReplyReader::new();
    reader.push(b"\n\nQT\r\n00P\r\n");
    assert!(reader.next_block().is_none(), "not complete yet");
    reader.push(b"\r\nBM\n00P\n\n");
    let first = Reply::from_lines(reader.next_block().expect("valid")).expect("valid");
    assert_eq!(
        (first.echo.as_str(), first.status().expect("valid").as_str()),
        ("QT", "00")
    );
    let second = Reply::from_lines(reader.next_block().expect("valid")).expect("valid");
    assert_eq!(second.echo, "BM");
    assert!(reader.next_block().is_none());
}

#[test]
fn requests_and_tags_are_checked() {
    assert_eq!(
        Request::tagged("BM", "a.b+c@1").expect("valid").to_bytes(),
        b"BM;a.b+c@1\n"
    );
    assert!(Request::tagged("BM", "bad;tag").is_err());
    assert!(Request::tagged("BM", "x".repeat(17)).is_err());
    let md = ScanRequest {
        continuous: Some((0, 0)),
        ..ScanRequest::single(44, 725)
    };
    assert_eq!(md.to_request().expect("valid").command, "MD0044072501000");
    assert_eq!(md.value_count(), 682);
    let clustered = ScanRequest {
        cluster: 3,
        ..ScanRequest::single(44, 725)
    };
    assert_eq!(clustered.value_count(), 228);
    assert!(ScanRequest::single(725, 44).to_request().is_err());
}
