"""The one exception a user sees: a one-line message saying what is wrong and what to do."""


class UserError(Exception):
    """Bad input from the user: printed as one line by the CLI, exit status 2."""

    exit_code = 2
