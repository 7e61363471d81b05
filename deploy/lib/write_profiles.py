#!/usr/bin/env python3
"""Writes the QoS classes and the files of participant profiles into a directory, with every
initial peer list replaced by the given peers; prints the written paths, one per line. Peers may
be host names (compose service names): each is resolved to an IPv4 address, waiting up to 60 s
for names whose containers are not up yet.

  write_profiles.py PROFILE[,PROFILE...] OUT_DIR [PEER,PEER,...]
"""

import socket
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import launch  # noqa: E402


def resolve(peer, wait_s=60.0):
    deadline = time.monotonic() + wait_s
    while True:
        try:
            return socket.gethostbyname(peer)
        except OSError:
            if time.monotonic() > deadline:
                print(f"write_profiles: cannot resolve peer '{peer}'", file=sys.stderr)
                return None
            time.sleep(0.5)


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    peers = [resolve(p) for p in (argv[2] if len(argv) > 2 else "").split(",") if p]
    if None in peers:
        return 1
    try:
        for f in launch.write_profiles([p for p in argv[0].split(",") if p], peers, Path(argv[1])):
            print(f)
    except launch.UsageError as e:
        print(f"write_profiles: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
