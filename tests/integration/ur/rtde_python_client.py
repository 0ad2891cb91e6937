#!/usr/bin/env python3
"""An independent UR client (stdlib only) run against `labmm ur-emulator`.

It follows the protocol as UR documents it, not labmm's C++ code: RTDE handshake (protocol 2,
controller version, outputs, inputs, start), decodes data packages with its own name->type
table, writes an input package, then checks the dashboard and the primary VERSION message.
Usage: rtde_python_client.py <labmm binary> <port offset>
"""
import socket
import struct
import subprocess
import sys
import time

TYPES = {"timestamp": "d", "actual_q": "6d", "actual_TCP_pose": "6d", "robot_mode": "i",
         "safety_mode": "i", "output_int_register_24": "i", "speed_scaling": "d",
         "actual_digital_input_bits": "Q", "joint_mode": "6i", "elbow_position": "3d"}
OFFICIAL = {"d": "DOUBLE", "6d": "VECTOR6D", "i": "INT32", "Q": "UINT64", "6i": "VECTOR6INT32",
            "3d": "VECTOR3D"}


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


class Rtde:
    def __init__(self, port):
        self.s = socket.create_connection(("127.0.0.1", port), timeout=1.0)
        self.s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = b""

    def send(self, ptype, payload=b""):
        self.s.sendall(struct.pack(">HB", len(payload) + 3, ptype) + payload)

    def recv(self):
        while True:
            if len(self.buf) >= 3:
                size, ptype = struct.unpack_from(">HB", self.buf)
                if size < 3:
                    fail("bad frame size %d" % size)
                if len(self.buf) >= size:
                    payload = self.buf[3:size]
                    self.buf = self.buf[size:]
                    return ptype, payload
            chunk = self.s.recv(4096)
            if not chunk:
                fail("RTDE connection closed")
            self.buf += chunk

    def request(self, ptype, payload=b""):
        self.send(ptype, payload)
        for _ in range(6):
            t, p = self.recv()
            if t == ptype:
                return p
        fail("no reply to %c" % ptype)


def main():
    binary, offset = sys.argv[1], int(sys.argv[2])
    emu = subprocess.Popen([binary, "ur-emulator", "--port-offset", str(offset), "--running",
                            "--duration", "20"], stdout=subprocess.PIPE)
    try:
        line = emu.stdout.readline().decode()
        if '"listening":true' not in line:
            fail("emulator did not start: " + line)
        r = Rtde(30004 + offset)
        if r.request(ord("V"), struct.pack(">H", 2)) != b"\x01":
            fail("protocol 2 refused")
        major, minor, bugfix, build = struct.unpack(">IIII", r.request(ord("v")))
        if major < 5:
            fail("expected an e-Series controller, got %d" % major)
        names = list(TYPES)
        reply = r.request(ord("O"), struct.pack(">d", 125.0) + ",".join(names).encode())
        recipe_id = reply[0]
        got = reply[1:].decode().split(",")
        want = [OFFICIAL[TYPES[n]] for n in names]
        if got != want:
            fail("output types %s != %s" % (got, want))
        bad = r.request(ord("O"), struct.pack(">d", 125.0) + b"timestamp,no_such_field")
        if b"NOT_FOUND" not in bad:
            fail("unknown field not answered NOT_FOUND")
        reply = r.request(ord("O"), struct.pack(">d", 125.0) + ",".join(names).encode())
        recipe_id = reply[0]
        reply = r.request(ord("I"), b"input_int_register_24,input_double_register_24")
        in_id = reply[0]
        if reply[1:] != b"INT32,DOUBLE" or in_id == 0:
            fail("input recipe reply %r" % reply)
        if r.request(ord("S")) != b"\x01":
            fail("start refused")
        fmt = ">" + "".join(TYPES[n] for n in names)
        size = struct.calcsize(fmt)
        stamps = []
        t0 = time.monotonic()
        while len(stamps) < 250:
            t, p = r.recv()
            if t != ord("U"):
                continue
            if p[0] != recipe_id or len(p) - 1 != size:
                fail("data package id %d size %d, expected %d %d" % (p[0], len(p) - 1, recipe_id, size))
            values = struct.unpack(fmt, p[1:])
            stamps.append(values[0])
            robot_mode = values[13]
            if robot_mode != 7:
                fail("robot_mode %d, expected RUNNING" % robot_mode)
        wall = time.monotonic() - t0
        if any(b <= a for a, b in zip(stamps, stamps[1:])):
            fail("timestamps not increasing")
        if stamps[0] < 40.0:
            fail("controller uptime %.1f s < 40 s" % stamps[0])
        rate = (len(stamps) - 1) / (stamps[-1] - stamps[0])
        if abs(rate - 125.0) > 1.0:
            fail("controller-time rate %.2f Hz, expected 125" % rate)
        r.send(ord("U"), struct.pack(">Bid", in_id, 4242, 0.5))
        if r.request(ord("P")) != b"\x01":
            fail("pause refused")
        d = socket.create_connection(("127.0.0.1", 29999 + offset), timeout=1.0)
        f = d.makefile("rwb")
        if not f.readline().startswith(b"Connected: Universal Robots Dashboard Server"):
            fail("dashboard greeting")
        for cmd, want_prefix in [(b"robotmode", b"Robotmode: RUNNING"), (b"PolyscopeVersion", b"URSoftware 5."),
                                 (b"programState", b"STOPPED"), (b"safetystatus", b"Safetystatus: NORMAL")]:
            f.write(cmd + b"\n")
            f.flush()
            answer = f.readline()
            if not answer.startswith(want_prefix):
                fail("dashboard %s -> %r" % (cmd, answer))
        p = socket.create_connection(("127.0.0.1", 30001 + offset), timeout=1.0)
        head = b""
        while len(head) < 5:
            head += p.recv(5 - len(head))
        size, ptype = struct.unpack(">iB", head)
        body = b""
        while len(body) < size - 5:
            body += p.recv(size - 5 - len(body))
        if ptype != 20 or body[9] != 3:
            fail("first primary package is not a VERSION message (type %d)" % ptype)
        name_len = body[10]
        project = body[11:11 + name_len].decode()
        vmajor = body[11 + name_len]
        if vmajor < 5:
            fail("primary version major %d" % vmajor)
        print("OK rtde %d.%d.%d.%d, %d packages at %.2f Hz (wall %.2f s), primary '%s' %d, dashboard ok"
              % (major, minor, bugfix, build, len(stamps), rate, wall, project, vmajor))
    finally:
        emu.terminate()
        emu.wait(timeout=5)


if __name__ == "__main__":
    main()
