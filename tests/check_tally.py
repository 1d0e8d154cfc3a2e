"""The tally of a script test's checks: every check is counted, a failed one
is printed, and the script's exit code says whether any failed. Checks may
come from the lanes of in_parallel."""
from concurrent.futures import ThreadPoolExecutor
import threading

passed, failed = 0, 0
_lock = threading.Lock()


def check(condition, message):
    """Counts a check; prints `message` when `condition` is false."""
    global passed, failed
    with _lock:
        if condition:
            passed += 1
        else:
            failed += 1
            print("FAIL", message, flush=True)


def in_parallel(*lanes):
    """Runs the lanes (functions without arguments) side by side, one per core
    of the two a test holds: their results, in order; an exception in a lane
    is raised here."""
    with ThreadPoolExecutor(max_workers=2) as pool:
        return [lane.result() for lane in [pool.submit(lane) for lane in lanes]]


def report():
    """Prints the tally; the exit code: 1 if a check failed, else 0."""
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0
