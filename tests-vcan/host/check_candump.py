#!/usr/bin/env python3
"""Host-side check, run by scripts/vcan-vm after the VM: python-can's candump-log reader (an
implementation independent of socketcan-rs) must find in the VM's `candump -L` logs (one per
interface) exactly the frames the VM test says it sent (candump-known.expected, one line per
frame: bus id ext rtr fd brs esi len data).

Usage: check_candump.py <artefacts dir>. Exit status 0 = pass; prints "N passed, M failed".
"""
import os
import sys

import can

IFACES = {"classic": os.environ.get("VCAN_IF", "vcan0"), "fd": os.environ.get("VCANFD_IF", "vcanfd0")}


def expected(path):
    rows = []
    with open(path, encoding="ascii") as f:
        for line in f:
            bus, ident, ext, rtr, fd, brs, esi, length, data = line.split()
            rows.append((IFACES[bus], int(ident, 16), ext == "1", rtr == "1", fd == "1",
                         brs == "1", esi == "1", int(length), b"" if data == "-" else bytes.fromhex(data)))
    return rows


def logged(path):
    rows = []
    for m in can.CanutilsLogReader(path):
        rows.append((m.channel, m.arbitration_id, m.is_extended_id, m.is_remote_frame, m.is_fd,
                     m.bitrate_switch, m.error_state_indicator, m.dlc, bytes(m.data or b"")))
    return rows


def main():
    art = sys.argv[1]
    want = expected(os.path.join(art, "candump-known.expected"))
    got = logged(os.path.join(art, "candump-known-classic.log")) + logged(
        os.path.join(art, "candump-known-fd.log"))
    passed = failed = 0
    for iface in sorted(set(IFACES.values())):
        w = [r for r in want if r[0] == iface]
        g = [r for r in got if r[0] == iface]
        if w == g and w:
            passed += 1
            print(f"check_candump: {iface}: {len(g)} frames match")
        else:
            failed += 1
            print(f"check_candump: {iface}: MISMATCH\n  want {w}\n  got  {g}")
    if len(got) != len(want):
        failed += 1
        print(f"check_candump: {len(got)} records in the log, {len(want)} expected")
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 and passed > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
