#!/usr/bin/env python3
"""A minimal on-board computer for the emulated iADCS-100 over CAN, written from
protocol/SPEC.md alone with python-can (SocketCAN, single frames: SPEC section 5.1) and
can-isotp (PyPI; module `isotp`, ISO-TP with normal fixed 29-bit addressing: SPEC section 5.2).
It puts the unit in Measurement mode, polls the sensor telemetry (74 bytes: the reply comes over
ISO-TP), commands the magnetorquers and reads them back (single frames). With --control it also
advances a lockstep simulation over UDP (simulator-control set, SPEC section 7; udp_client.py).

    python3 can_client.py --iface vcan0 [--fd] [--control 127.0.0.1:47001] [--cycles N]

Each cycle prints one JSON line: the sensor telemetry (SensorTm, AA 35, with its payload in
hex) and the dipoles set and read back (SetDipoleAllMtqs AA 90, GetDipoleAllMtqs AA 91).
"""

import argparse
import json
import os
import struct
import sys
import time

import can
import isotp

UNIT, OBC = 0x30, 0xF1  # SPEC section 5: default node addresses
KIND_REQUEST, KIND_RESPONSE, KIND_ERROR, KIND_TELEMETRY = 0, 1, 2, 3
PRIORITY = {KIND_REQUEST: 3, KIND_RESPONSE: 3, KIND_ERROR: 2, KIND_TELEMETRY: 5}
FD_LENGTHS = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64]
TIMEOUT = 5.0


def single_frame_id(kind: int, group: int, cmd: int) -> int:
    """SPEC 5.1: priority bits 28-26, kind 25-24, group 23-16, cmd 15-8, unit address 7-0."""
    return (PRIORITY[kind] << 26) | (kind << 24) | (group << 16) | (cmd << 8) | UNIT


class Unit:
    def __init__(self, iface: str, fd: bool):
        self.fd = fd
        # Only 29-bit ids ending in the unit's address: its single frames and its ISO-TP
        # channel 18DAF130.
        self.bus = can.interface.Bus(channel=iface, interface="socketcan", fd=fd,
                                     can_filters=[{"can_id": UNIT, "can_mask": 0xFF, "extended": True}])
        self.frames = can.BufferedReader()
        self.notifier = can.Notifier(self.bus, [self.frames], timeout=0.01)
        addr = isotp.Address(isotp.AddressingMode.NormalFixed_29bits,
                             source_address=OBC, target_address=UNIT)  # 18DA30F1 / 18DAF130
        params = {"tx_padding": 0xCC, "tx_data_length": 64 if fd else 8, "can_fd": fd,
                  "bitrate_switch": fd, "blocking_send": True}
        self.tp = isotp.NotifierBasedCanStack(self.bus, self.notifier, address=addr, params=params)
        self.tp.start()

    def close(self):
        self.tp.stop()
        self.notifier.stop()
        self.bus.shutdown()

    def call(self, group: int, cmd: int, payload: bytes = b"", size: int = 0) -> bytes:
        """Sends a request as a single frame (every request here fits one) and returns the
        response payload (`size` bytes), from a single frame or an ISO-TP message."""
        data = bytes(payload)
        if self.fd:  # FD frames are padded with CC to a valid FD length
            data += b"\xcc" * (next(n for n in FD_LENGTHS if n >= len(data)) - len(data))
        self.bus.send(can.Message(arbitration_id=single_frame_id(KIND_REQUEST, group, cmd),
                                  is_extended_id=True, data=data, is_fd=self.fd,
                                  bitrate_switch=self.fd), timeout=TIMEOUT)
        deadline = time.monotonic() + TIMEOUT
        while time.monotonic() < deadline:
            msg = self.tp.recv(block=False)
            if msg is not None:  # ISO-TP: kind | group | cmd | payload (SPEC section 2)
                kind, body = msg[0], bytes(msg[3:])
                if (msg[1], msg[2]) != (group, cmd) or kind == KIND_TELEMETRY:
                    continue
                return self._reply(group, cmd, kind, body, size)
            m = self.frames.get_message(timeout=0.005)
            if m is None:
                continue
            aid = m.arbitration_id
            if (aid >> 16) & 0xFF == 0xDA:  # an ISO-TP frame: the stack has it
                continue
            kind = (aid >> 24) & 3
            if kind in (KIND_REQUEST, KIND_TELEMETRY) or ((aid >> 16) & 0xFF, (aid >> 8) & 0xFF) != (group, cmd):
                continue
            return self._reply(group, cmd, kind, bytes(m.data), size)
        raise TimeoutError(f"{group:02X} {cmd:02X}: no reply within {TIMEOUT} s")

    @staticmethod
    def _reply(group, cmd, kind, body, size):
        if kind == KIND_ERROR:
            code, detail = struct.unpack(">BH", body[:3])
            raise RuntimeError(f"{group:02X} {cmd:02X} refused: code {code}, detail {detail}")
        return body[:size]  # an FD single frame carries CC padding after the payload


def sensor_tm(p: bytes) -> dict:
    """SensorTm (74 bytes): field uT, accel m/s2, gyro 1 and 2 mdeg/s, tracker time and q."""
    v = struct.unpack(">3f3f3f3fQH4f", p)
    return {"mag_ut": v[0:3], "accel_mps2": v[3:6], "gyro1_mdps": v[6:9], "gyro2_mdps": v[9:12],
            "st_time_ms": v[12] * 1000 + v[13], "st_q": v[14:18], "hex": p.hex()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--iface", required=True, help="SocketCAN interface, e.g. vcan0")
    ap.add_argument("--fd", action="store_true", help="CAN FD (interface MTU 72)")
    ap.add_argument("--control", help="HOST:PORT of the control port (lockstep: Step after each cycle)")
    ap.add_argument("--cycles", type=int, default=5)
    ap.add_argument("--steps", type=int, default=10, help="simulation steps per cycle (lockstep)")
    args = ap.parse_args()
    control = None
    if args.control:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        from udp_client import Peer  # the standard-library UDP client next to this file
        control = Peer(args.control, sim=True)
        control.call(0xE0, 0x04, struct.pack(">I", 1))  # Step(1): the first sample
    unit = Unit(args.iface, args.fd)
    try:
        unit.call(0x36, 0x03)  # ModeMeasurement
        for k in range(args.cycles):
            tm = sensor_tm(unit.call(0xAA, 0x35, size=74))  # GetSensorTm
            m = k % 4 + 1
            want = [12 * m, -18 * m, 24 * m]  # mA.m2, within the rods' limits (Z: 100)
            unit.call(0xAA, 0x90, struct.pack(">3h", *want))  # SetDipoleAllMtqs
            got = list(struct.unpack(">3h", unit.call(0xAA, 0x91, size=6)))  # GetDipoleAllMtqs
            print(json.dumps({"cycle": k, "sensor": tm, "dipole_set_ma_m2": want,
                              "dipole_read_ma_m2": got}), flush=True)
            if control and k + 1 < args.cycles:
                control.call(0xE0, 0x04, struct.pack(">I", args.steps))  # Step(N)
    finally:
        unit.close()


if __name__ == "__main__":
    main()
