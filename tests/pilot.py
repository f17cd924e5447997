"""What the TUI tests share: waiting until the app's workers and the screen have settled."""


async def settle(app, pilot) -> None:
    """Let every worker (verification, planning, comparison, re-plans in child processes) finish and the
    screen catch up; a finished worker may start the next, hence the rounds."""
    for _ in range(3):
        await app.workers.wait_for_complete()
        await pilot.pause()
