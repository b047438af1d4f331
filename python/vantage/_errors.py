"""vantage.Error: every failure of the library, as the CLI reports it."""


class Error(Exception):
    """A vantage failure: the CLI's one-line message (naming the file and line or item, or the
    option) and its exit-code class.

    Attributes: message (str), category ("usage", "input", "io" or "internal"), exit_code (the
    CLI's: 1 for usage errors, 2 for everything else), file and line (the input named, or None).
    """

    def __init__(self, message, category="internal", exit_code=2, file=None, line=None):
        super().__init__(message)
        self.message = message
        self.category = category
        self.exit_code = exit_code
        self.file = file
        self.line = line
