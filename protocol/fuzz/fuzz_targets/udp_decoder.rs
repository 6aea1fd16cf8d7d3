//! Arbitrary datagrams into the UDP decoder (both message sets): never panics; an accepted
//! datagram re-encodes to exactly the same bytes.
#![no_main]
use iadcs_protocol::{sim, udp, unit};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut out = [0u8; udp::MAX_FRAME];
    if let Ok((repr, m)) = udp::decode::<unit::Message>(data) {
        let n = udp::encode(&m, repr.seq, repr.sim_time_ns, &mut out).expect("re-encodes");
        assert_eq!(&out[..n], data);
    }
    if let Ok((repr, m)) = udp::decode::<sim::Message>(data) {
        let n = udp::encode(&m, repr.seq, repr.sim_time_ns, &mut out).expect("re-encodes");
        assert_eq!(&out[..n], data);
    }
});
