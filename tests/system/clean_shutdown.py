#!/usr/bin/env python3
"""Runs one system test and then checks that it shut down cleanly (docs/faults.md, "Clean
shutdown"): no process of the tested executables (--bin) still alive that was not running
before, and no Fast DDS shared-memory file in /dev/shm created during the test that no process
maps or holds open. ctest runs every system test through it.

  clean_shutdown.py --bin DIR -- COMMAND [ARGS...]

Exit code: the test's own when it failed or was skipped (77); 1 when the test passed but left
something behind; 0 otherwise.
"""

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from stack_test import shm_files, shm_in_use  # noqa: E402

SKIP = 77


def processes_of(bindir):
    """pid -> executable of every live, non-zombie process whose executable is in `bindir`."""
    found = {}
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            exe = os.readlink(f"/proc/{pid}/exe")
            with open(f"/proc/{pid}/stat") as fh:
                state = fh.read().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and Path(exe.replace(" (deleted)", "")).parent == bindir:
            found[int(pid)] = exe
    return found


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("command", nargs=argparse.REMAINDER)
    a = p.parse_args()
    cmd = a.command[1:] if a.command[:1] == ["--"] else a.command
    if not cmd:
        p.error("no test command")
    bindir = Path(a.bin).resolve()
    procs_before = processes_of(bindir)
    shm_before = shm_files()
    rc = subprocess.call(cmd)
    if rc != 0:
        return rc
    # Processes get a moment to be reaped after the test's launcher returned.
    deadline = time.monotonic() + 5.0
    while True:
        left = {pid: exe for pid, exe in processes_of(bindir).items() if pid not in procs_before}
        if not left or time.monotonic() > deadline:
            break
        time.sleep(0.2)
    stale = sorted(shm_files() - shm_before - shm_in_use())
    ok = True
    if left:
        print(f"FAIL: clean shutdown: processes left running: {left}", flush=True)
        ok = False
    else:
        print("ok: clean shutdown: no process of the test's executables left running", flush=True)
    if stale:
        print(f"FAIL: clean shutdown: stale Fast DDS shared-memory files in /dev/shm: {stale}", flush=True)
        ok = False
    else:
        print("ok: clean shutdown: no stale Fast DDS shared-memory file left in /dev/shm", flush=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
