//! The Wireshark dissector's message table (`wireshark/iadcs_fields.lua`) is generated from the
//! crate's layout tables: every command of both sets, every payload type and enumeration. The
//! dissector itself is run by tshark on captures in the workspace test
//! `tests/wireshark_dissector.rs`.
mod common;

use common::check_generated;
use common::gen::wireshark_lua;

#[test]
fn wireshark_field_table_is_current() {
    check_generated("wireshark/iadcs_fields.lua", &wireshark_lua());
}

#[test]
fn the_field_table_names_every_command_of_both_sets() {
    let lua = wireshark_lua();
    for op in iadcs_protocol::unit::Op::ALL {
        let key = format!("[0x{:04X}] = {{ name = \"{}\"", op.id().to_u16(), op.name());
        assert!(lua.contains(&key), "{key} missing");
    }
    for op in iadcs_protocol::sim::Op::ALL {
        let key = format!("[0x{:04X}] = {{ name = \"{}\"", op.id().to_u16(), op.name());
        assert!(lua.contains(&key), "{key} missing");
    }
}
