"""Tokens of Cassandra's ``.pomdp`` format, each carrying the line it came from.

The format (pomdp-solve's ``pomdp-file-spec``, also read by SARSOP/APPL and POMDPs.jl's
POMDPFiles) is free-form: a matrix may run over any number of lines, and ``T:a:s:s' 0.5`` needs no
spaces.  So the parser works on a token stream, and every token remembers its line number so that
an error can name the line and quote it.

Speed and memory matter (the flat RockSample(7, 8) file has ~425k lines, ~3M tokens), so tokens
are two flat lists, texts and line numbers, made by ``str.split`` a chunk of lines at a time; a
token's kind is read off its first character when the parser needs it, and a malformed number is
caught where it is converted.
"""

from __future__ import annotations


class CassandraFormatError(ValueError):
    """A malformed ``.pomdp`` file.  The message names the line number and quotes the line.

    Attributes:
        line: 1-based line number (0 when the problem is not tied to one line).
        text: the offending line's text (stripped), or "".
        source: the file's path or label.
    """

    def __init__(self, message: str, line: int = 0, text: str = "", source: str = ""):
        self.line, self.text, self.source = line, text, source
        where = f"{source}:" if source else ""
        if line:
            message = f"{where}line {line}: {message}\n    {text}"
        elif where:
            message = f"{where} {message}"
        super().__init__(message)


_KIND = {":": "colon", "*": "star"}
_KIND.update({c: "num" for c in "0123456789+-."})


def kind(text: str) -> str:
    """ "colon", "star", "num", "name" or "bad", from the token's first character."""
    k = _KIND.get(text[0])
    if k is not None:
        if k != "num" and len(text) > 1:
            return "bad"
        return k
    return "name" if text[0].isalpha() else "bad"


def tokenize_lines(lines: list[str], start: int, stop: int) -> tuple[list[str], list[int]]:
    """Tokens of ``lines[start:stop]``, dropping ``#`` comments.

    Returns:
        ``(texts, line_numbers)``: token texts and their 1-based line numbers.
    """
    texts: list[str] = []
    nums: list[int] = []
    for no in range(start, stop):
        raw = lines[no]
        if "#" in raw:
            raw = raw.split("#", 1)[0]
        if ":" in raw:
            raw = raw.replace(":", " : ")
        toks = raw.split()
        if toks:
            texts.extend(toks)
            nums.extend([no + 1] * len(toks))
    return texts, nums


def tokenize(text: str) -> tuple[list[str], list[int], list[str]]:
    """All tokens of a file: ``(texts, line_numbers, lines)`` (see :func:`tokenize_lines`)."""
    lines = text.splitlines()
    texts, nums = tokenize_lines(lines, 0, len(lines))
    return texts, nums, lines
