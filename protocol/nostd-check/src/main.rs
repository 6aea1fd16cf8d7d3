//! Exercise every layer of iadcs-protocol from a freestanding binary (no std, no alloc).
#![no_std]
#![no_main]

use core::panic::PanicInfo;

use iadcs_protocol::can::{self, Endpoint, Role};
use iadcs_protocol::unit::{Command, DateTime, Message};
use iadcs_protocol::{uart, udp};

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    loop {}
}

/// Entry point (never linked on the host: this crate is only `cargo check`ed).
#[no_mangle]
pub extern "C" fn _start() -> ! {
    let msg = Message::Request(Command::SetDateTime(DateTime {
        seconds: 1,
        millis: 2,
    }));
    let mut buf = [0u8; uart::MAX_WIRE];
    let mut ok = 0usize;
    if let Ok(n) = uart::encode(&msg, &mut buf) {
        let mut d: uart::Deframer = uart::Deframer::new();
        for &b in &buf[..n] {
            if let Some(Ok(f)) = d.push(b) {
                ok += usize::from(f.message() == Ok(msg));
            }
        }
    }
    let mut dgram = [0u8; udp::MAX_FRAME];
    if let Ok(n) = udp::encode(&msg, 1, 2, &mut dgram) {
        ok += usize::from(udp::decode::<Message>(&dgram[..n]).is_ok());
    }
    let mut obc = Endpoint::new(Role::Obc, can::Config::CLASSIC);
    let mut unit = Endpoint::new(Role::Unit, can::Config::CLASSIC);
    if obc.send(&msg, 0).is_ok() {
        while let Ok(Some(f)) = obc.poll(0) {
            ok += usize::from(matches!(unit.receive(&f, 0), Ok(Some(_))));
        }
    }
    loop {
        core::hint::black_box(ok);
    }
}
