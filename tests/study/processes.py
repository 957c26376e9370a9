"""Processes a study test starts: each is kept in `running` and killed by its pid when the test
ends, whatever the outcome (`run_main`)."""
import os
import signal

running = []


def kill_all():
    for p in running:
        try:
            os.kill(p.pid, signal.SIGKILL)
            p.wait()
        except ProcessLookupError:
            pass


def run_main(main):
    try:
        main()
    finally:
        kill_all()
