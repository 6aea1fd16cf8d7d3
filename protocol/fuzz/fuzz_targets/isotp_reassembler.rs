//! Arbitrary CAN frames into the ISO-TP receiver and the unit's CAN endpoint: never panics.
//! Input: a sequence of `[flags][len][data…]` records (flags bit 0: frame on the ISO-TP rx
//! id, bit 1: FD, bits 2-7: time step in ms).
#![no_main]
use iadcs_protocol::can::{self, CanFrame, Endpoint, Role};
use iadcs_protocol::isotp::{self, Receiver, RxEvent};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut rx: Receiver<300> = Receiver::new(isotp::Config::CLASSIC);
    let mut ep = Endpoint::new(Role::Unit, can::Config::CLASSIC);
    let mut ep_fd = Endpoint::new(Role::Unit, can::Config::FD);
    let (_, rx_id) = ep.isotp_ids();
    let mut now = 0u64;
    let mut rest = data;
    while let [flags, len, tail @ ..] = rest {
        let n = (*len as usize % 65).min(tail.len());
        let (frame, next) = tail.split_at(n);
        rest = next;
        now += u64::from(flags >> 2) * 1000;
        if let Ok(RxEvent::Complete(k)) = rx.on_frame(frame, now) {
            assert!(k <= 300);
            let _ = rx.message(k);
        }
        let _ = rx.poll(now);
        let id = if flags & 1 != 0 {
            rx_id
        } else {
            u32::from_be_bytes([0, 0, frame.first().copied().unwrap_or(0), 0x30]) | 0x0300_0000
        };
        let f = if flags & 2 != 0 {
            CanFrame::new_fd(id, true, false, frame)
        } else {
            CanFrame::new(id, true, frame)
        };
        if let Ok(f) = f {
            let _ = ep.receive(&f, now);
            let _ = ep_fd.receive(&f, now);
            while let Ok(Some(_)) = ep.poll(now) {}
            while let Ok(Some(_)) = ep_fd.poll(now) {}
        }
    }
});
