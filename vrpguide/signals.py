"""SIGINT and SIGTERM as a request to stop: a batch or a sweep finishes what it can and keeps what it finished."""

import contextlib
import signal
import threading


@contextlib.contextmanager
def setting(event):
    """While the block runs (in the main thread), SIGINT and SIGTERM set ``event`` and are recorded, nothing more.

    Yields the list of the names of the signals received.  Outside the main thread (where handlers cannot be
    set) the block runs as it is.  The previous handlers are restored afterwards (the default one where there
    was none from Python).
    """
    received = []
    if threading.current_thread() is not threading.main_thread():
        yield received
        return

    def handler(number, frame):
        received.append(signal.Signals(number).name)
        event.set()

    previous = {number: signal.signal(number, handler) for number in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield received
    finally:
        for number, action in previous.items():
            signal.signal(number, action if action is not None else signal.SIG_DFL)
