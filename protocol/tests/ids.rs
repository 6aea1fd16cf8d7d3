//! Every command's ID against the hand-written table of `common/ids.rs` (see its doc for
//! which IDs come from ESA's `PFineADCS.java` and which are ours). SPEC.md's command table
//! and the golden tests' headers would otherwise follow whatever the crate says.
mod common;

use std::collections::BTreeSet;

use common::ids::{SIM_IDS, UNIT_IDS};
use iadcs_protocol::{sim, unit, CommandId};

/// `ops` (name, id, decoded back from the literal id) against `table`: same names, no
/// duplicates on either side, and every id equal to the literal one.
fn check(
    set: &str,
    table: &[(&str, u8, u8)],
    ops: Vec<(&'static str, CommandId, Option<&'static str>)>,
) {
    let names: BTreeSet<&str> = table.iter().map(|e| e.0).collect();
    assert_eq!(
        names.len(),
        table.len(),
        "{set}: a name repeats in the table"
    );
    let ids: BTreeSet<(u8, u8)> = table.iter().map(|e| (e.1, e.2)).collect();
    assert_eq!(ids.len(), table.len(), "{set}: an ID repeats in the table");
    let op_names: BTreeSet<&str> = ops.iter().map(|o| o.0).collect();
    assert_eq!(op_names.len(), ops.len(), "{set}: an op name repeats");
    assert_eq!(
        op_names.difference(&names).collect::<Vec<_>>(),
        Vec::<&&str>::new(),
        "{set}: ops missing from the hand-written table"
    );
    assert_eq!(
        names.difference(&op_names).collect::<Vec<_>>(),
        Vec::<&&str>::new(),
        "{set}: table entries that are no op of the crate"
    );
    for (name, id, back) in &ops {
        let &(_, g, c) = table.iter().find(|e| e.0 == *name).unwrap();
        assert_eq!(
            (id.group, id.cmd),
            (g, c),
            "{set} {name}: crate {:#04X} {:#04X}, table {g:#04X} {c:#04X}",
            id.group,
            id.cmd
        );
        assert_eq!(
            *back,
            Some(*name),
            "{set}: from_id({g:#04X} {c:#04X}) is not {name}"
        );
    }
}

#[test]
fn unit_ids_match_the_hand_written_table() {
    let ops = unit::Op::ALL
        .iter()
        .map(|&op| {
            let &(_, g, c) = UNIT_IDS
                .iter()
                .find(|e| e.0 == op.name())
                .unwrap_or(&("", 0, 0));
            let back = unit::Op::from_id(CommandId::new(g, c)).map(unit::Op::name);
            (op.name(), op.id(), back)
        })
        .collect();
    check("unit", UNIT_IDS, ops);
}

#[test]
fn sim_ids_match_the_hand_written_table() {
    let ops = sim::Op::ALL
        .iter()
        .map(|&op| {
            let &(_, g, c) = SIM_IDS
                .iter()
                .find(|e| e.0 == op.name())
                .unwrap_or(&("", 0, 0));
            let back = sim::Op::from_id(CommandId::new(g, c)).map(sim::Op::name);
            (op.name(), op.id(), back)
        })
        .collect();
    check("sim", SIM_IDS, ops);
}

#[test]
fn the_two_tables_share_no_id() {
    let unit: BTreeSet<(u8, u8)> = UNIT_IDS.iter().map(|e| (e.1, e.2)).collect();
    assert!(SIM_IDS.iter().all(|e| !unit.contains(&(e.1, e.2))));
}
