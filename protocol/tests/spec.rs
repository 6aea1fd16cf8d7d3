//! SPEC.md is checked against the crate: its generated tables are current, every example is
//! what the encoder emits for the example's value, and every message appears in it.
mod common;

use std::collections::BTreeMap;

use common::gen::{commands_md, examples_md, layouts_md};
use common::golden::{self, sim_cases, unit_cases};
use common::{check_region, hex, to_hex};
use iadcs_protocol::can::{self, CanFrame, Endpoint, Role};
use iadcs_protocol::unit::{Command, DateTime, Message, Response, RwSpeeds};
use iadcs_protocol::{sim, uart, udp, unit, CommandId, ErrorCode, ErrorReply, Kind};

const SPEC: &str = "SPEC.md";

fn spec() -> String {
    std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(SPEC)).unwrap()
}

/// Lines of the fenced blocks opened with ```` ```frames ````: label → lines after the label.
fn frames() -> BTreeMap<String, Vec<String>> {
    let mut out: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut inside = false;
    for line in spec().lines() {
        if line.starts_with("```") {
            inside = line.trim() == "```frames";
            continue;
        }
        if inside {
            let (label, rest) = line.split_once(' ').unwrap();
            out.entry(label.to_string())
                .or_default()
                .push(rest.trim().to_string());
        }
    }
    out
}

fn one(f: &BTreeMap<String, Vec<String>>, label: &str) -> Vec<u8> {
    let v = f
        .get(label)
        .unwrap_or_else(|| panic!("SPEC.md has no example `{label}`"));
    assert_eq!(v.len(), 1);
    hex(&v[0])
}

#[test]
fn generated_tables_are_current() {
    check_region(SPEC, "commands:unit", &commands_md(false));
    check_region(SPEC, "commands:sim", &commands_md(true));
    check_region(SPEC, "layouts", &layouts_md());
    check_region(SPEC, "examples", &examples_md());
}

#[test]
fn every_message_example_is_the_encoders_output_and_every_message_appears() {
    let text = spec();
    let block = text
        .split("<!-- BEGIN examples -->")
        .nth(1)
        .unwrap()
        .split("<!-- END examples -->")
        .next()
        .unwrap();
    let mut seen = Vec::new();
    for line in block
        .lines()
        .filter(|l| l.starts_with("unit ") || l.starts_with("sim "))
    {
        let t: Vec<&str> = line.split_whitespace().collect();
        let (set, tag, g, c, name) = (t[0], t[1], t[2], t[3], t[4]);
        let bytes = hex(&t[5..].join(" "));
        let id = CommandId::new(
            u8::from_str_radix(g, 16).unwrap(),
            u8::from_str_radix(c, 16).unwrap(),
        );
        let kind = Kind::ALL.into_iter().find(|k| k.tag() == tag).unwrap();
        assert_eq!(bytes[..3], [kind as u8, id.group, id.cmd], "{line}");
        let mut out = [0u8; 300];
        let n = if set == "unit" {
            assert_eq!(unit::Op::from_id(id).unwrap().name(), name);
            let (m, _) = unit_cases()
                .into_iter()
                .find(|(m, _)| m.kind() == kind && m.id() == id)
                .unwrap();
            m.encode_unit(&mut out).unwrap()
        } else {
            assert_eq!(sim::Op::from_id(id).unwrap().name(), name);
            let (m, _) = sim_cases()
                .into_iter()
                .find(|(m, _)| m.kind() == kind && m.id() == id)
                .unwrap();
            m.encode_unit(&mut out).unwrap()
        };
        assert_eq!(to_hex(&out[..n]), to_hex(&bytes), "SPEC example: {line}");
        seen.push((set == "sim", kind, id));
    }
    for op in unit::Op::ALL {
        assert!(
            text.contains(&format!("`{}` | `{}`", op.id(), op.name())),
            "{} missing from the command table",
            op.name()
        );
        for kind in Kind::ALL {
            if op.payload_size(kind).is_some() {
                assert!(
                    seen.contains(&(false, kind, op.id())),
                    "no SPEC example of {kind:?} {}",
                    op.name()
                );
            }
        }
    }
    for op in sim::Op::ALL {
        assert!(
            text.contains(&format!("`{}` | `{}`", op.id(), op.name())),
            "{} missing from the command table",
            op.name()
        );
        assert!(
            seen.contains(&(true, Kind::Request, op.id())),
            "no SPEC example of {}",
            op.name()
        );
    }
    for k in sim::FaultKind::VALUES {
        assert!(
            text.contains(&format!("| `{}` |", k.1)),
            "fault kind {} missing from the fault table",
            k.1
        );
    }
    for t in common::gen::all_types() {
        assert!(
            text.contains(&format!("#### `{}`", t.name)),
            "layout of {} missing",
            t.name
        );
    }
}

fn set_date() -> Message {
    Message::Request(Command::SetDateTime(golden::datetime()))
}

#[test]
fn udp_examples() {
    let f = frames();
    let mut b = [0u8; udp::MAX_FRAME];
    let n = udp::encode(&set_date(), 0x0102, 1_000_000_000, &mut b).unwrap();
    assert_eq!(to_hex(&b[..n]), to_hex(&one(&f, "udp-1")));
    let tlm = Message::Telemetry(Response::GetSpeedAllRws(RwSpeeds {
        rpm: [1000, -2000, 0],
    }));
    let n = udp::encode(&tlm, 7, 5_000_000_000, &mut b).unwrap();
    assert_eq!(to_hex(&b[..n]), to_hex(&one(&f, "udp-2")));
    let step = sim::Message::Request(sim::Command::Step(sim::StepCount { steps: 10 }));
    let n = udp::encode(&step, 1, 0, &mut b).unwrap();
    assert_eq!(to_hex(&b[..n]), to_hex(&one(&f, "udp-3")));
    let err = Message::Error(
        golden::UNKNOWN,
        ErrorReply::new(ErrorCode::UnknownCommand, 0),
    );
    let n = udp::encode(&err, 9, 0, &mut b).unwrap();
    assert_eq!(to_hex(&b[..n]), to_hex(&one(&f, "udp-4")));
    assert_eq!(udp::decode::<Message>(&one(&f, "udp-4")).unwrap().1, err);
}

#[test]
fn uart_examples() {
    let f = frames();
    let mut b = [0u8; uart::MAX_WIRE];
    let cases = [
        ("uart-1", set_date()),
        (
            "uart-2",
            Message::Response(Response::Identify(golden::identity())),
        ),
        ("uart-3", Message::Request(Command::ModeIdle)),
    ];
    for (label, m) in cases {
        let n = uart::encode(&m, &mut b).unwrap();
        assert_eq!(to_hex(&b[..n]), to_hex(&one(&f, label)), "{label}");
        assert_eq!(
            n,
            uart::wire_len(m.encode_payload(&mut [0; 300]).unwrap()),
            "{label}: stated frame length"
        );
    }
}

fn candump(frames: &[CanFrame]) -> Vec<String> {
    frames
        .iter()
        .map(|fr| {
            fr.candump("x", 0)
                .to_string()
                .split_whitespace()
                .last()
                .unwrap()
                .to_string()
        })
        .collect()
}

#[test]
fn can_examples() {
    let f = frames();
    let get = |l: &str| f.get(l).unwrap_or_else(|| panic!("no example {l}")).clone();
    let single = |m: &Message, fd| can::encode_single(m, can::UNIT_ADDRESS, fd, fd).unwrap();
    assert_eq!(candump(&[single(&set_date(), false)]), get("can-1"));
    assert_eq!(
        candump(&[single(&Message::Request(Command::GetSensorTm), false)]),
        get("can-2")
    );
    let att = Message::Response(Response::GetAttitudeTm(golden::attitude_tm()));
    assert_eq!(candump(&[single(&att, true)]), get("can-3"));
    let e = Message::Error(
        unit::Op::SetDateTime.id(),
        ErrorReply::new(ErrorCode::BadLength, 6),
    );
    assert_eq!(candump(&[single(&e, false)]), get("can-4"));
    // ISO-TP: the frames on the bus, both directions, in order
    for (label, cfg) in [
        ("isotp-1", can::Config::CLASSIC),
        ("isotp-2", can::Config::FD),
    ] {
        let mut unit = Endpoint::new(Role::Unit, cfg);
        let mut obc = Endpoint::new(Role::Obc, cfg);
        let m = Message::Response(Response::GetSensorTm(golden::sensor_tm()));
        unit.send(&m, 0).unwrap();
        let mut bus = Vec::new();
        let mut got = None;
        for _ in 0..50 {
            while let Some(fr) = unit.poll(0).unwrap() {
                bus.push(fr);
                if let Some(x) = obc.receive(&fr, 0).unwrap() {
                    got = Some(x);
                }
            }
            while let Some(fr) = obc.poll(0).unwrap() {
                bus.push(fr);
                unit.receive(&fr, 0).unwrap();
            }
        }
        assert_eq!(got, Some(m));
        assert_eq!(candump(&bus), get(label), "{label}");
    }
    let _ = DateTime::default();
}
