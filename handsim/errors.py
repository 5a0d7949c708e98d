"""Errors a user can cause: each carries one line that says what is wrong and how to fix it."""


class HandsimError(ValueError):
    """A user mistake (bad file, bad argument, bad input); the CLI prints it without a traceback."""


class ScenarioError(HandsimError):
    """A scenario file or object that does not validate."""
