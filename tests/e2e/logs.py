"""What the e2e cases wait for in a process's log."""
import time


def wait_for_line(path, text, seconds):
    """True once the file at `path` holds `text`, polled for at most `seconds`."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        try:
            with open(path) as f:
                if text in f.read():
                    return True
        except FileNotFoundError:
            pass
        time.sleep(0.1)
    return False
