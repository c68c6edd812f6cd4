#!/usr/bin/env python3
"""Example bridge: drives vdt's hand live over the vdt-hand-stream protocol.

Standard library only. It shows everything a bridge for a real tracker or
data glove has to do (docs/hand.md, "Hand-sample stream"): build one
vdt-hand-trace sample line per reading (palm position in mm, quaternion
[w, x, y, z], 5 or 15 flex values in [0, 1], time on the device's own clock in
seconds, strictly increasing) and send it as one UDP datagram.

Two sources of readings, for demos and tests:

  hand_bridge.py --to udp://127.0.0.1:5005 circle [--rate 120] [--seconds 5]
      a palm circling above the table, the hand closing half-way round;
  hand_bridge.py --to udp://127.0.0.1:5005 replay TRACE [--speed 1]
      a recorded trace, line by line at its own times.

To make a real bridge, write a generator like circle_readings() that
yields your device's readings.
Start the receiver first (`vdt teach --live udp://127.0.0.1:5005 ...` or
`vdt gui --input udp://127.0.0.1:5005`). With --allow-remote on the receiver,
pass the token it printed with --token.
"""

import argparse
import json
import math
import socket
import sys
import time

# Sample lines have a 64 KiB limit in the format; real ones are ~200 bytes.
MAX_DATAGRAM_BYTES = 64 * 1024


def parse_udp_uri(uri):
    """'udp://HOST:PORT' -> (host, port)."""
    if not uri.startswith("udp://") or ":" not in uri[6:]:
        raise ValueError("expected udp://HOST:PORT, got %r" % uri)
    host, port = uri[6:].rsplit(":", 1)
    return host.strip("[]"), int(port)


def sample_line(t, position_mm, quaternion_wxyz, flex, keys=(), token=None):
    """One vdt-hand-trace v1 sample line (the stream's datagram payload)."""
    sample = {
        "t": round(t, 9),
        "palm": {"position": [round(v, 6) for v in position_mm],
                 "quaternion": [round(v, 9) for v in quaternion_wxyz]},
        "flex": [round(min(1.0, max(0.0, f)), 6) for f in flex],
    }
    if keys:
        sample["keys"] = list(keys)
    if token:
        sample["token"] = token
    line = json.dumps(sample, separators=(", ", ": "))
    if len(line.encode()) > MAX_DATAGRAM_BYTES:
        raise ValueError("sample line over 64 KiB")
    return line


def circle_readings(rate, seconds):
    """(t, position_mm, quaternion, flex, keys) of a palm circling at 150 mm
    radius, 200 mm above the table, palm down; fingers close on the second
    half of each turn."""
    down = (math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0)  # 90 deg about y
    for i in range(int(rate * seconds)):
        t = i / rate
        a = 2 * math.pi * t / 4.0  # one turn in 4 s
        position = (250 + 150 * math.cos(a), 150 * math.sin(a), 200.0)
        grasp = 1.0 if math.sin(a) < 0 else 0.0
        yield t, position, down, [grasp] * 5, ()


def replay_readings(path, speed):
    """The samples of a recorded trace, paced by their own times."""
    with open(path, encoding="utf-8") as f:
        header = json.loads(f.readline())
        if header.get("format") != "vdt-hand-trace":
            raise ValueError("%s: not a vdt-hand-trace file" % path)
        for line in f:
            if line.strip():
                s = json.loads(line)
                if not s.get("valid", True):
                    continue
                yield (s["t"] / speed, s["palm"]["position"], s["palm"]["quaternion"],
                       s["flex"], s.get("keys", ()))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--to", required=True, help="receiver, udp://HOST:PORT")
    parser.add_argument("--token", help="the receiver's token (with --allow-remote)")
    sub = parser.add_subparsers(dest="source", required=True)
    circle = sub.add_parser("circle", help="a palm circling above the table")
    circle.add_argument("--rate", type=float, default=120.0, help="samples a second")
    circle.add_argument("--seconds", type=float, default=5.0, help="how long")
    replay = sub.add_parser("replay", help="a recorded trace")
    replay.add_argument("trace")
    replay.add_argument("--speed", type=float, default=1.0, help="2: twice as fast")
    args = parser.parse_args(argv)

    host, port = parse_udp_uri(args.to)
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_DGRAM)
    if args.source == "circle":
        readings = circle_readings(args.rate, args.seconds)
    else:
        readings = replay_readings(args.trace, args.speed)

    # Send each reading when its time has come; the device clock is t itself.
    start = time.monotonic()
    t0 = None
    sent = 0
    for t, position, quaternion, flex, keys in readings:
        t0 = t if t0 is None else t0
        delay = start + (t - t0) - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        line = sample_line(t, position, quaternion, flex, keys, args.token)
        sock.sendto(line.encode("utf-8"), (host, port))
        sent += 1
    print(json.dumps({"sent": sent}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
