//! Every message against its hand-written golden bytes (SPEC.md), both ways.
mod common;

use common::golden::{sim_cases, unit_cases};
use common::hex;
use common::ids::{id_bytes, SIM_IDS, UNIT_IDS};
use iadcs_protocol::layout::Wire;
use iadcs_protocol::{sim, unit, Kind};

/// The expected unit `[kind][group][cmd][payload]`, its header written out by hand: the kind
/// byte from SPEC.md and the ID from the hand-written table for the message's command (so a
/// wrong ID in the crate cannot produce its own expectation).
fn unit_bytes(kind: Kind, id: [u8; 2], payload_hex: &str) -> Vec<u8> {
    let k = match kind {
        Kind::Request => 0,
        Kind::Response => 1,
        Kind::Error => 2,
        Kind::Telemetry => 3,
    };
    let mut v = vec![k, id[0], id[1]];
    v.extend(hex(payload_hex));
    v
}

#[test]
fn unit_messages_match_golden_bytes() {
    for (m, h) in unit_cases() {
        let op = unit::Op::from_id(m.id()).expect("a unit command");
        let want = unit_bytes(m.kind(), id_bytes(UNIT_IDS, op.name()), &h);
        let mut out = [0u8; 300];
        let n = m.encode_unit(&mut out).unwrap();
        assert_eq!(&out[..n], &want[..], "encoding of {m:?}");
        assert_eq!(
            unit::Message::decode_unit(&want).unwrap(),
            m,
            "decoding of {h}"
        );
    }
}

#[test]
fn sim_messages_match_golden_bytes() {
    for (m, h) in sim_cases() {
        let op = sim::Op::from_id(m.id()).expect("a simulator command");
        let want = unit_bytes(m.kind(), id_bytes(SIM_IDS, op.name()), &h);
        let mut out = [0u8; 300];
        let n = m.encode_unit(&mut out).unwrap();
        assert_eq!(&out[..n], &want[..], "encoding of {m:?}");
        assert_eq!(
            sim::Message::decode_unit(&want).unwrap(),
            m,
            "decoding of {h}"
        );
    }
}

#[test]
fn every_message_has_a_golden() {
    let cases = unit_cases();
    for op in unit::Op::ALL {
        for kind in Kind::ALL {
            if op.payload_size(kind).is_none() {
                continue;
            }
            assert!(
                cases
                    .iter()
                    .any(|(m, _)| m.kind() == kind && m.id() == op.id()),
                "no golden for {kind:?} {}",
                op.name()
            );
        }
    }
    let cases = sim_cases();
    for op in sim::Op::ALL {
        for kind in [Kind::Request, Kind::Response, Kind::Error] {
            assert!(
                cases
                    .iter()
                    .any(|(m, _)| m.kind() == kind && m.id() == op.id()),
                "no golden for {kind:?} {}",
                op.name()
            );
        }
    }
}

#[test]
fn frame_sizes_are_those_of_the_esa_model() {
    assert_eq!(unit::SensorTm::SIZE, 74);
    assert_eq!(unit::ActuatorTm::SIZE, 21);
    assert_eq!(unit::AttitudeTm::SIZE, 28);
    assert_eq!(unit::PowerStatus::SIZE, 24);
    assert_eq!(unit::StandardTm::SIZE, 60);
    assert_eq!(unit::ExtendedTm::SIZE, 183);
    assert_eq!(unit::ExtSensorTm::SIZE, 154);
    assert_eq!(unit::ExtActuatorTm::SIZE, 53);
    assert_eq!(unit::ExtAttitudeTm::SIZE, 36);
    assert_eq!(unit::MagneticTm::SIZE, 32);
    assert_eq!(unit::SunPointingStatus::SIZE, 25);
    // ESA's 56 bytes plus our `state` and `error_rad` (SPEC §8).
    assert_eq!(unit::TargetPointingStatus::SIZE, 61);
    assert_eq!(unit::SunSensors::SIZE, 96);
}

#[test]
fn ids_follow_esa_and_deduplicate_its_repeats() {
    use unit::Op;
    assert_eq!(
        Op::Identify.id(),
        iadcs_protocol::CommandId::new(0xAA, 0x01)
    );
    assert_eq!(Op::GetSensorTm.id().to_u16(), 0xAA35);
    assert_eq!(Op::SetHilStatus.id().to_u16(), 0xAA50);
    assert_eq!(Op::SetSpeedAllRws.id().to_u16(), 0xAA89);
    assert_eq!(Op::SetDipoleAllMtqs.id().to_u16(), 0xAA90);
    // ESA: RW-Y and RW-Z are both 0xA4; gyro 1 and 2 are both 0xC0.
    assert_eq!(Op::SetRwYSpeed.id().group, 0xA4);
    assert_eq!(Op::SetRwZSpeed.id().group, 0xA5);
    assert_eq!(Op::HilSetGyro1Rate.id().group, 0xC0);
    assert_eq!(Op::HilSetGyro2Rate.id().group, 0xC1);
    let mut ids: Vec<u16> = Op::ALL.iter().map(|o| o.id().to_u16()).collect();
    ids.extend(sim::Op::ALL.iter().map(|o| o.id().to_u16()));
    let n = ids.len();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), n, "command IDs are unique across both sets");
    assert!(Op::ALL
        .iter()
        .all(|o| !matches!(o.id().group, 0xDA | 0xDB | 0xE0)));
}
