"""tableclear's errors: one class per exit-code class of the CLI (docs/cli.md#exit-codes).

Every error raised by the library is a :class:`tableclear.Error` whose ``exit_code`` is the code
``tableclear`` would exit with for the same input, and whose message is the CLI's message.
"""


class Error(Exception):
    """Base class of tableclear's errors. ``exit_code``: the CLI's exit code for it."""

    exit_code = 40


class UsageError(Error, ValueError):
    """A bad argument or option value (the CLI's 30: bad command line)."""

    exit_code = 30


class FileNotFound(Error, FileNotFoundError):
    """An input file does not exist or cannot be read (31)."""

    exit_code = 31


class MalformedFile(Error):
    """An input file is not valid JSON / PDDL / mesh / cloud syntax (32)."""

    exit_code = 32


class InvalidContent(Error):
    """A well-formed input with a missing key, a wrong type or a bad value (33); also no table
    found in a cloud, as ``tableclear perceive`` says."""

    exit_code = 33


class OutputError(Error, OSError):
    """An output file or folder cannot be written (34)."""

    exit_code = 34


class InternalError(Error, RuntimeError):
    """A bug: an unexpected exception inside tableclear (40)."""

    exit_code = 40


_BY_CODE = {c.exit_code: c for c in (UsageError, FileNotFound, MalformedFile, InvalidContent,
                                     OutputError, InternalError)}


def error_for_exit_code(code):
    """The error class of an exit code (the generic Error for codes of no class of their own)."""
    cls = _BY_CODE.get(code)
    if cls is not None:
        return cls
    return type("Error%d" % code, (Error,), {"exit_code": code})
