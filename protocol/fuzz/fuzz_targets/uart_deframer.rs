//! Arbitrary bytes into the UART deframer: never panics; every frame it accepts decodes to a
//! message that re-encodes to a frame the deframer accepts again with the same content.
#![no_main]
use iadcs_protocol::uart::{self, Deframer};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut d: Deframer = Deframer::new();
    for &b in data {
        let msg = match d.push(b) {
            Some(Ok(frame)) => frame.message(),
            _ => continue,
        };
        if let Ok(m) = msg {
            let mut out = [0u8; uart::MAX_WIRE];
            let n = uart::encode(&m, &mut out).expect("a decoded message re-encodes");
            let mut d2: Deframer = Deframer::new();
            let mut got = None;
            for &x in &out[..n] {
                if let Some(r) = d2.push(x) {
                    got = Some(
                        r.expect("re-encoded frame is valid")
                            .message()
                            .expect("decodes"),
                    );
                }
            }
            assert_eq!(got, Some(m));
        }
    }
});
