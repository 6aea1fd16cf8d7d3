#!/usr/bin/env python3
"""Host-side check, run by scripts/vcan-vm after the VM: cantools decodes the `candump -L` logs
of the VM test `protocol_frames` with protocol/iadcs.dbc, and every signal of every frame must
equal the value the VM sent (protocol-frames.expected, written from the typed messages).

Expected lines: `<bus> <id hex> <kind tag> <command> <path>=<value>|<unit> ...`; values are in
the unit's own units (mA.m2, mA, mW, mV are scaled to SI here, independently of the DBC, and
the DBC's unit must be the SI one); enum values are names. The logs are read with python-can.
CAN FD frames longer than 8 bytes have no DBC message (the DBC is classic CAN); they are
counted and left to tests/host_protocol_frames.rs.

Usage: check_dbc_signals.py <artefacts dir>. Exit status 0 = pass.
"""
import os
import struct
import sys

import can
import cantools

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DBC = os.path.join(ROOT, "protocol", "iadcs.dbc")
LOGS = {"classic": "protocol-frames-classic.log", "fd": "protocol-frames-fd.log"}
EXPECTED = "protocol-frames.expected"
# The unit's milli-units and the SI unit of the DBC signal.
SI = {"mA.m2": (0.001, "A.m2"), "mA": (0.001, "A"), "mW": (0.001, "W"), "mV": (0.001, "V")}


def signal_name(path):
    return path.replace("].", "_").replace("[", "_").replace(".", "_").replace("]", "")


def f32(x):
    return struct.unpack(">f", struct.pack(">f", x))[0]


def is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def close(a, b):
    return abs(float(a) - float(b)) <= 1e-9 * max(1.0, abs(float(b)))


def check_frame(db, want, msg, errors):
    bus, ident, tag, name, *sigs = want.split(" ")
    where = f"{bus} {ident} {tag}_{name}"
    if msg.arbitration_id != int(ident, 16) or not msg.is_extended_id:
        errors.append(f"{where}: log has id {msg.arbitration_id:08X}")
        return 0
    data = bytes(msg.data or b"")
    dbc_msg = db.get_message_by_frame_id(msg.arbitration_id)
    if dbc_msg.name != f"{tag}_{name}":
        errors.append(f"{where}: DBC names it {dbc_msg.name}")
    if dbc_msg.length != len(data):
        errors.append(f"{where}: DBC length {dbc_msg.length} != {len(data)} data bytes")
        return 0
    got = dbc_msg.decode(data, decode_choices=True, scaling=True) if data else {}
    expected = {}
    for s in sigs:
        path, rest = s.split("=", 1)
        value, unit = rest.split("|", 1)
        expected[signal_name(path)] = (value, unit)
    if set(got) != set(expected):
        errors.append(f"{where}: cantools signals {sorted(got)} != sent {sorted(expected)}")
        return 0
    n = 0
    for sig in dbc_msg.signals:
        value, unit = expected[sig.name]
        factor, si_unit = SI.get(unit, (1, unit))
        if (sig.unit or "") != si_unit:
            errors.append(f"{where}.{sig.name}: DBC unit {sig.unit!r}, want {si_unit!r}")
        have = got[sig.name]
        if not is_number(value):
            ok = str(have) == value
        elif sig.is_float:
            ok = close(have, f32(float(value)) * factor)
        elif factor == 1:
            ok = not isinstance(have, float) and int(have) == int(value)
        else:
            ok = close(have, int(value) * factor)
        if not ok:
            errors.append(f"{where}.{sig.name}: cantools {have!r}, sent {value} {unit}")
        n += 1
    return n


def main():
    art = sys.argv[1]
    db = cantools.database.load_file(DBC)
    with open(os.path.join(art, EXPECTED), encoding="ascii") as f:
        expected = [line.rstrip("\n") for line in f if line.strip()]
    errors = []
    frames = signals = fd_only = 0
    for bus, log in LOGS.items():
        want = [w for w in expected if w.split(" ", 1)[0] == bus]
        got = list(can.CanutilsLogReader(os.path.join(art, log)))
        if len(got) != len(want) or not want:
            errors.append(f"{bus}: {len(got)} frames in {log}, {len(want)} sent")
            continue
        for w, m in zip(want, got):
            if m.is_fd != (bus == "fd"):
                errors.append(f"{bus}: frame type of {m}")
            if len(m.data or b"") > 8:
                fd_only += 1
                continue
            signals += check_frame(db, w, m, errors)
            frames += 1
    for e in errors[:50]:
        print(f"check_dbc_signals: {e}")
    print(f"check_dbc_signals: {frames} frames, {signals} signals decoded by cantools, "
          f"{len(errors)} mismatches; {fd_only} FD frames > 8 bytes (no DBC message)")
    # 255 classic single-frame messages x 3 samples, on each bus
    ok = not errors and frames >= 1530 and signals > 0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
