#!/usr/bin/env python3
"""An on-board computer written from protocol/SPEC.md alone: python-can for the single frames
(SPEC §5.1) and can-isotp (PyPI, module `isotp`) for ISO-TP (SPEC §5.2, normal fixed 29-bit
addressing), every payload packed and unpacked with `struct` from the byte layouts of SPEC §6.2.
Nothing of this repository's Rust code is used: this is the independent implementation the
daemon's CAN link is checked against (tests-vcan/tests/daemon_can.rs runs it inside the VM).

    obc_client.py --iface vcan0 [--fd] --ctl '["/bin/adcs-hil", "ctl", "--control", "127.0.0.1:P"]'

The daemon runs in lockstep; the client advances it by running the `--ctl` command with
`--json step N` (the simulator-control port, SPEC §7). It prints one JSON object on stdout:
every request with its reply, the checks it made (`checks`: name -> true/false) and the
figures the Rust test checks again (wheel speeds, the last SensorTm payload in hex).
"""

import argparse
import json
import math
import struct
import subprocess
import sys
import time

import can
import isotp

UNIT = 0x30
OBC = 0xF1
# SPEC §2 kinds and §5.1 priorities
REQUEST, RESPONSE, ERROR, TELEMETRY = 0, 1, 2, 3
PRIORITY = {REQUEST: 3, RESPONSE: 3, ERROR: 2, TELEMETRY: 5}
# SPEC §2 error codes
UNKNOWN_COMMAND, BAD_LENGTH, OUT_OF_RANGE = 1, 2, 3
FD_LENGTHS = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64]
TIMEOUT = 5.0

# SPEC §6.1 command ids (group, cmd)
IDENTIFY = (0xAA, 0x01)
GET_SENSOR_TM = (0xAA, 0x35)
SET_SPEED_ALL_RWS = (0xAA, 0x89)
GET_SPEED_ALL_RWS = (0xAA, 0x8A)
SET_RW_X_ACCEL = (0xA3, 0x03)
UNKNOWN = (0xAA, 0xEE)


def sf_id(kind, cid):
    """SPEC §5.1: priority 28-26, kind 25-24, group 23-16, cmd 15-8, unit address 7-0."""
    return (PRIORITY[kind] << 26) | (kind << 24) | (cid[0] << 16) | (cid[1] << 8) | UNIT


def fd_len(n):
    return next(l for l in FD_LENGTHS if l >= n)


class Obc:
    def __init__(self, iface, fd, ctl):
        self.fd = fd
        self.ctl = ctl
        # Kernel filter: only 29-bit ids whose low byte is the unit's address (every single
        # frame of the unit, SPEC §5.1, and the ISO-TP channel 18DAF130), so bus junk never
        # reaches this process.
        self.bus = can.interface.Bus(
            channel=iface,
            interface="socketcan",
            fd=fd,
            can_filters=[{"can_id": UNIT, "can_mask": 0xFF, "extended": True}],
        )
        self.frames = can.BufferedReader()
        self.notifier = can.Notifier(self.bus, [self.frames], timeout=0.01)
        addr = isotp.Address(
            isotp.AddressingMode.NormalFixed_29bits, source_address=OBC, target_address=UNIT
        )
        # SPEC §5.2: the same ids as the kernel's 18DA30F1 (to the unit) / 18DAF130 (from it).
        assert addr.get_tx_arbitration_id() == 0x18DA30F1, hex(addr.get_tx_arbitration_id())
        assert addr.get_rx_arbitration_id() == 0x18DAF130, hex(addr.get_rx_arbitration_id())
        params = {
            "tx_padding": 0xCC,
            "tx_data_length": 64 if fd else 8,
            "can_fd": fd,
            "bitrate_switch": fd,
            "blocking_send": True,
            "rx_flowcontrol_timeout": 1000,
            "rx_consecutive_frame_timeout": 1000,
        }
        self.tp = isotp.NotifierBasedCanStack(self.bus, self.notifier, address=addr, params=params)
        self.tp.start()
        self.log = []
        self.requests = 0
        self.answered = 0
        self.isotp_replies = 0
        self.isotp_requests = 0

    def close(self):
        self.tp.stop()
        self.notifier.stop()
        self.bus.shutdown()

    # -------------------------------------------------------------- sending
    def send_sf(self, cid, payload=b""):
        data = bytes(payload)
        if self.fd:
            data = data + b"\xcc" * (fd_len(len(data)) - len(data))
        msg = can.Message(
            arbitration_id=sf_id(REQUEST, cid),
            is_extended_id=True,
            data=data,
            is_fd=self.fd,
            bitrate_switch=self.fd,
        )
        self.bus.send(msg, timeout=TIMEOUT)

    def send_isotp(self, cid, payload=b""):
        # SPEC §2 transport-independent form: kind | group | cmd | payload
        self.tp.send(bytes([REQUEST, cid[0], cid[1]]) + bytes(payload), send_timeout=TIMEOUT)
        self.isotp_requests += 1

    # -------------------------------------------------------------- receiving
    def reply(self, cid, sent_len):
        """The unit's reply to a request of `cid`: a single frame or an ISO-TP message.
        Returns (kind, payload, via)."""
        deadline = time.monotonic() + TIMEOUT
        while time.monotonic() < deadline:
            data = self.tp.recv(block=False)
            if data is not None:
                data = bytes(data)
                self.isotp_replies += 1
                kind, got = data[0], (data[1], data[2])
                if got != cid:
                    raise RuntimeError(f"ISO-TP reply for {got} while waiting for {cid}")
                return kind, data[3:], "isotp"
            m = self.frames.get_message(timeout=0.005)
            if m is None:
                continue
            aid = m.arbitration_id
            if (aid >> 16) & 0xFF == 0xDA:  # ISO-TP (the stack has it too)
                continue
            kind = (aid >> 24) & 3
            prio = (aid >> 26) & 7
            got = ((aid >> 16) & 0xFF, (aid >> 8) & 0xFF)
            if kind == REQUEST:
                continue  # another OBC's request (not ours: no echo)
            if prio != PRIORITY[kind]:
                raise RuntimeError(f"frame {aid:08X}: priority {prio} for kind {kind}")
            if got != cid:
                raise RuntimeError(f"reply {aid:08X} for {got} while waiting for {cid}")
            return kind, bytes(m.data), "fd" if m.is_fd else "classic"
        raise TimeoutError(f"no reply to {cid} within {TIMEOUT} s")

    def call(self, cid, payload=b"", via="sf"):
        self.requests += 1
        if via == "sf":
            self.send_sf(cid, payload)
        else:
            self.send_isotp(cid, payload)
        kind, data, how = self.reply(cid, len(payload))
        self.answered += 1
        self.log.append(
            {"id": f"{cid[0]:02X} {cid[1]:02X}", "sent": via, "len": len(payload),
             "kind": kind, "reply": how, "reply_len": len(data)}
        )
        return kind, data

    def response(self, cid, payload=b"", via="sf", length=None):
        kind, data = self.call(cid, payload, via)
        if kind != RESPONSE:
            raise RuntimeError(f"{cid}: kind {kind}, data {data.hex()}")
        if length is not None:
            # FD single frames are padded with CC to the next FD length (SPEC §5.1)
            if self.fd and len(data) > length:
                assert set(data[length:]) <= {0xCC}, data.hex()
                data = data[:length]
            if len(data) != length:
                raise RuntimeError(f"{cid}: {len(data)} bytes, expected {length}")
        return data

    def error(self, cid, payload=b"", via="sf"):
        kind, data = self.call(cid, payload, via)
        if kind != ERROR:
            raise RuntimeError(f"{cid} accepted: kind {kind}")
        code, detail = struct.unpack(">BH", data[:3])  # SPEC ErrorReply: code u8, detail u16
        return code, detail

    def step(self, n):
        out = subprocess.run(self.ctl + ["--json", "--timeout", "60", "step", str(n)],
                             check=True, capture_output=True, text=True).stdout
        return json.loads(out)["sim_time_s"]


def sensor_tm(data):
    """SPEC §6.2 SensorTm, 74 bytes, big-endian."""
    assert len(data) == 74, len(data)
    f = struct.unpack(">3f3f3f3fQH4f", data)
    return {
        "mag_ut": f[0:3], "accel_mps2": f[3:6], "gyro1_mdps": f[6:9], "gyro2_mdps": f[9:12],
        "st_time_s": f[12], "st_time_ms": f[13], "st_q": f[14:18],
    }


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def speeds(obc):
    return list(struct.unpack(">3h", obc.response(GET_SPEED_ALL_RWS, length=6)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--iface", required=True)
    ap.add_argument("--fd", action="store_true")
    ap.add_argument("--ctl", required=True, help="JSON list: the adcs-hil ctl command")
    ap.add_argument("--target", default="1000,-600,400", help="SetSpeedAllRws, rpm")
    a = ap.parse_args()
    obc = Obc(a.iface, a.fd, json.loads(a.ctl))
    checks = {}
    res = {"iface": a.iface, "fd": a.fd, "checks": checks}
    try:
        ident = obc.response(IDENTIFY, length=8)
        res["identity"] = ident.decode("ascii", "replace")

        # Sensor telemetry: 74 bytes, so the reply is ISO-TP (77-byte FF + CFs), asked for with
        # a single frame and with an ISO-TP single frame; both at the same lockstep time, 1 s
        # in (every sensor has sampled; the star tracker has not acquired yet: its quaternion
        # is the initial identity, still of unit norm).
        obc.step(10)
        raw_sf = obc.response(GET_SENSOR_TM, length=74)
        raw_tp = obc.response(GET_SENSOR_TM, via="isotp", length=74)
        checks["sensor_tm_same_both_ways"] = raw_sf == raw_tp
        s = sensor_tm(raw_sf)
        res["sensor_tm_first"] = s
        checks["st_q_unit_norm"] = abs(norm(s["st_q"]) - 1.0) < 1e-5
        checks["mag_field_leo"] = 15.0 < norm(s["mag_ut"]) < 70.0
        # PicSat's tip-off rate is 1.78 deg/s: both gyros see it (mdeg/s; noise ~1 %, biases)
        g1, g2 = norm(s["gyro1_mdps"]), norm(s["gyro2_mdps"])
        res["gyro_norms_mdps"] = [g1, g2]
        checks["gyro_rates"] = all(1500.0 < g < 2100.0 for g in (g1, g2)) and abs(g1 - g2) < 0.1 * g1
        checks["finite"] = all(math.isfinite(x) for k in ("mag_ut", "accel_mps2", "gyro1_mdps", "gyro2_mdps", "st_q") for x in s[k])

        # Wheels: all three by speed over ISO-TP (9 bytes: FF + CF classic, escaped SF on FD),
        # then stepped; the speed telemetry approaches the set point.
        target = [int(x) for x in a.target.split(",")]
        w0 = speeds(obc)
        res["wheel_speeds_start"] = w0
        checks["wheels_start_at_rest"] = all(abs(w) <= 1 for w in w0)
        ack = obc.response(SET_SPEED_ALL_RWS, struct.pack(">3h", *target), via="isotp", length=0)
        checks["set_speed_acked"] = ack == b""
        trace = []
        for _ in range(15):  # 15 s of simulation in 1 s steps of 10 × 0.1 s
            t = obc.step(10)
            trace.append([t] + speeds(obc))
        res["wheel_trace"] = trace
        res["wheel_target"] = target
        err = [[abs(r[1 + i] - target[i]) for i in range(3)] for r in trace]
        # the error shrinks (never grows by more than the 1 rpm quantum) until it is small
        checks["wheels_approach_target"] = all(
            err[k + 1][i] <= err[k][i] + 2 or err[k][i] <= 0.02 * abs(target[i]) + 3
            for k in range(len(err) - 1) for i in range(3))
        final = trace[-1][1:]
        res["wheel_speeds_final"] = final
        checks["wheels_reached_target"] = all(
            abs(final[i] - target[i]) <= 0.02 * abs(target[i]) + 3 for i in range(3))

        # Wheel X by acceleration (a single frame of 2 bytes): +50 rpm/s for 2 s.
        x0 = speeds(obc)[0]
        ack = obc.response(SET_RW_X_ACCEL, struct.pack(">h", 50), length=0)
        checks["set_accel_acked"] = ack == b""
        obc.step(20)
        x1 = speeds(obc)[0]
        res["rw_x_accel_delta_rpm"] = x1 - x0
        checks["rw_x_accelerates"] = 80 <= x1 - x0 <= 120

        # Message errors are answered with Error frames (SPEC §2, §5.1).
        code, detail = obc.error(UNKNOWN)
        checks["unknown_command"] = (code, detail) == (UNKNOWN_COMMAND, 0)
        code, detail = obc.error(SET_SPEED_ALL_RWS, struct.pack(">2h", 1, 2))
        checks["bad_length"] = (code, detail) == (BAD_LENGTH, 6)
        code, detail = obc.error(SET_RW_X_ACCEL, struct.pack(">h", 200))
        checks["out_of_range"] = (code, detail) == (OUT_OF_RANGE, 0)

        # The last SensorTm, for the Rust test to compare with the UDP link's at the same time.
        raw = obc.response(GET_SENSOR_TM, length=74)
        res["sensor_tm_last_hex"] = raw.hex()
        s = sensor_tm(raw)
        res["sensor_tm_last"] = s
        checks["st_q_unit_norm_last"] = abs(norm(s["st_q"]) - 1.0) < 1e-5
        g1, g2 = norm(s["gyro1_mdps"]), norm(s["gyro2_mdps"])
        checks["gyro_rates_agree_last"] = 0.0 < g1 < 10000.0 and abs(g1 - g2) < 0.1 * g1
    except Exception as e:  # reported, not hidden: the Rust test fails on it
        res["exception"] = f"{type(e).__name__}: {e}"
    finally:
        obc.close()
    res["requests"] = obc.requests
    res["answered"] = obc.answered
    res["isotp_requests"] = obc.isotp_requests
    res["isotp_replies"] = obc.isotp_replies
    res["log"] = obc.log
    res["ok"] = "exception" not in res and all(checks.values())
    print(json.dumps(res))
    return 0 if res["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
