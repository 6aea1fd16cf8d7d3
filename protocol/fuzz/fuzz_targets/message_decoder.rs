//! Arbitrary `[kind][group][cmd][payload…]` into both message decoders: never panics; an
//! accepted message re-encodes to exactly the input (the encoding is canonical).
#![no_main]
use iadcs_protocol::{sim, unit};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut out = [0u8; iadcs_protocol::MAX_MESSAGE];
    if let Ok(m) = unit::Message::decode_unit(data) {
        let n = m.encode_unit(&mut out).expect("re-encodes");
        assert_eq!(&out[..n], data);
    }
    if let Ok(m) = sim::Message::decode_unit(data) {
        let n = m.encode_unit(&mut out).expect("re-encodes");
        assert_eq!(&out[..n], data);
    }
});
