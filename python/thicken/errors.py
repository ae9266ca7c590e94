"""The package's exceptions, raised with the CLI's messages by the compiled core and the readers."""


class Error(RuntimeError):
    """Any error thicken reports (the CLI's non-zero exits)."""


class InputError(Error, ValueError):
    """Bad input, as the CLI's exit code 2: the message names the key, the value and what is
    allowed."""


class RunFailure(Error):
    """A run that could not go on (the CLI's exit code 1); its summary and checkpoint are
    written."""
