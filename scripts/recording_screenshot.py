"""Saves what the rerun viewer shows of a recording once it has read all of it.

Usage: recording_screenshot.py RERUN RECORDING.rrd OUT.png PORT

The viewer (the `rerun` program RERUN) runs headless, without a window or a pointer, on
gRPC port PORT; it is asked for a screenshot every 2 s until three in a row are the same
(a large recording takes a while to read), and that one is kept.
"""

import hashlib
import os
import signal
import subprocess
import sys
import time

from rerun.experimental import ViewerClient

WINDOW = "1600x1000"
PERIOD_S = 2.0
SAME_IN_A_ROW = 3
ATTEMPTS = 150


# Every PNG starts with its signature and ends with its IEND chunk.
PNG_START = b"\x89PNG\r\n\x1a\n"
PNG_END = b"IEND\xaeB`\x82"


def written(path, timeout_s=30.0):
    """The digest of the PNG at `path` once the viewer has written all of it (it writes
    the file after answering), or None if it does not within `timeout_s`."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            with open(path, "rb") as shot:
                data = shot.read()
            if data.startswith(PNG_START) and data.endswith(PNG_END):
                return hashlib.sha256(data).hexdigest()
        except FileNotFoundError:
            pass
        time.sleep(0.1)
    return None


def main():
    rerun, recording, out, port = sys.argv[1:5]
    log = open(out + ".viewer.log", "w")
    viewer = subprocess.Popen(
        [rerun, recording, "--headless", "--window-size", WINDOW, "--port", port],
        stdout=log,
        stderr=subprocess.STDOUT,
        # The `rerun` of pip is a wrapper that starts the viewer as its child: both are
        # stopped together, as a group.
        start_new_session=True,
    )
    try:
        client, last, same = None, None, 0
        for attempt in range(ATTEMPTS):
            time.sleep(PERIOD_S)
            if viewer.poll() is not None:
                sys.exit(f"the viewer exited ({viewer.returncode}) (is port {port} taken?); see {log.name}")
            shot = f"{out}.{attempt}.png"
            try:
                client = client or ViewerClient.connect(f"rerun+http://127.0.0.1:{port}/proxy")
                client.save_screenshot(shot)
            except Exception as err:  # not listening yet
                print(f"waiting for the viewer: {err}", file=sys.stderr)
                client = None
                last, same = None, 0
                continue
            current = written(shot)
            same = same + 1 if current is not None and current == last else 1
            last = current
            if same >= SAME_IN_A_ROW:
                os.replace(shot, out)
                return
            if os.path.exists(shot):
                os.remove(shot)
        sys.exit(f"{recording}: the view still changed after {ATTEMPTS * PERIOD_S:.0f} s")
    finally:
        try:
            os.killpg(viewer.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        viewer.wait()
        log.close()


if __name__ == "__main__":
    main()
