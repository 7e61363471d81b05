#!/usr/bin/env python3
"""Writes the QoS classes and the file of one participant profile into a directory, with every
initial peer list replaced by the given addresses; prints the written paths, one per line.

  write_profiles.py PROFILE OUT_DIR [ADDR,ADDR,...]
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import launch  # noqa: E402


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    peers = [p for p in (argv[2] if len(argv) > 2 else "").split(",") if p]
    try:
        for f in launch.write_profiles(argv[0], peers, Path(argv[1])):
            print(f)
    except launch.UsageError as e:
        print(f"write_profiles: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
