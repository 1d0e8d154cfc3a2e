"""The tally of a script test's checks: every check is counted, a failed one
is printed, and the script's exit code says whether any failed."""

passed, failed = 0, 0


def check(condition, message):
    """Counts a check; prints `message` when `condition` is false."""
    global passed, failed
    if condition:
        passed += 1
    else:
        failed += 1
        print("FAIL", message)


def report():
    """Prints the tally; the exit code: 1 if a check failed, else 0."""
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0
