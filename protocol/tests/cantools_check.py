#!/usr/bin/env python3
"""Decode CAN frames with cantools and protocol/iadcs.dbc; check every signal's value.

Usage: cantools_check.py DBC FRAMES. Each FRAMES line: `<id hex> <data hex or -> name=value …`
(physical values as the Rust test computed them from the crate's layout). Exits 1 on any
mismatch, printing each; on success prints `cantools-ok <frames> <signals>`.
"""
import sys

import cantools


def main():
    db = cantools.database.load_file(sys.argv[1])
    frames = signals = 0
    errors = []
    with open(sys.argv[2]) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            frame_id = int(parts[0], 16)
            data = b"" if parts[1] == "-" else bytes.fromhex(parts[1])
            expected = dict(kv.split("=", 1) for kv in parts[2:])
            msg = db.get_message_by_frame_id(frame_id)
            if not msg.is_extended_frame:
                errors.append(f"{msg.name}: not an extended-id message")
            if msg.length != len(data):
                errors.append(f"{msg.name}: DBC length {msg.length} != frame length {len(data)}")
                continue
            got = msg.decode(data, decode_choices=False, scaling=True) if data else {}
            if set(got) != set(expected):
                errors.append(f"{msg.name}: signals {sorted(got)} != expected {sorted(expected)}")
                continue
            for name, text in expected.items():
                want = float(text) if any(c in text for c in ".eE") else int(text)
                have = got[name]
                if isinstance(want, int) and not isinstance(have, float):
                    ok = have == want
                else:
                    ok = abs(float(have) - float(want)) <= 1e-9 * max(1.0, abs(float(want)))
                if not ok:
                    errors.append(f"{msg.name}.{name}: cantools {have!r} != expected {want!r}")
                signals += 1
            frames += 1
    for e in errors:
        print(e)
    if errors:
        sys.exit(1)
    print(f"cantools-ok {frames} {signals}")


if __name__ == "__main__":
    main()
