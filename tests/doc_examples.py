"""The examples of README.md and docs/*.md: finding the fenced blocks, and comparing a console
block's printed lines with what its commands print.

The conventions (docs/index.md, "Examples are tests"):

- A fenced ```` ```yaml ```` block is a whole spec file (a joint, a run, a fitting, a
  multi-document or fittings file): it is read, built and checked, and every joint's check must
  pass (a failure is shown by a console block running ``tubejoin build``, its error printed). A
  block whose last non-blank line before the fence is ``<!-- fragment -->`` is a piece of a
  spec: it is only parsed as YAML.
- A ```` ```console ```` block holds ``$ command`` lines, each followed by the lines it prints
  (standard output and standard error together). The commands of one page run in order in one
  temporary folder holding a copy of ``samples/``; a leading ``pip install ... &&`` is dropped
  (the test runs where the package is installed). A command line ending in ``\\`` continues on
  the next line.
- A command's exit status is checked too: a command fails (exits non-zero) when a line it
  shows is an error or a verdict other than ok — ``tubejoin: error: ...`` (build, bridge, any
  refused command), ``<file>: FAILED: ...`` (check) or ``<joint> (<file>): invalid: ...`` (also
  ``failed:``, ``error:``; batch, validate) — and every other command exits 0.
- Printed lines are compared line by line: the text exactly, each number to the digits the page
  shows (``0.00974`` matches a printed ``0.0097412``, not ``0.0099``; ``18,799`` needs the
  printed thousands separator; ``1.8799e-05`` needs the printed exponent), timings (a number
  followed by `` s``) not at all, a word ``...`` stands for any one word (a count that depends
  on a dependency's version) and a line ``...`` for any number of lines.
- A ```` ```python ```` block runs in a fresh namespace (each block stands alone, as a reader
  copies it), the page's blocks in order in one temporary folder holding a copy of
  ``samples/``; ``<!-- fragment -->`` before it only compiles it. What it prints is compared
  with its ``# prints: <line>`` comments, in order, by the console rules (numbers to the digits
  shown, ``...``); a block without them must print nothing, so no output is shown that is not
  checked.
- Any other fence (``sh``, ``bash``, ``json``, none) is text, not run.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FRAGMENT = "<!-- fragment -->"
RUN_LANGUAGES = ("yaml", "console", "python")

_FENCE = re.compile(r"^```(\S*)\s*$")
_NUMBER = re.compile(r"(?<![\w.])-?\d[\d,]*(?:\.\d+)?(?:e[-+]?\d+)?(?![\w])")
_TIMING = re.compile(r"(?<![\w.])\d[\d,]*(?:\.\d+)? s\b")
_PIP = re.compile(r"^pip install \S+(?: \S+)* && ")
_PRINTS = re.compile(r"#\s*prints:\s?(.*)$")
_FAILURE = re.compile(r"^(?:tubejoin: error: |\S.*?: (?:FAILED|invalid|failed|error): )")


def pages() -> list[Path]:
    """README.md and every docs/*.md, so pages added later are tested too."""
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


@dataclass(frozen=True)
class Block:
    """One fenced block of a page: its language, text, first line (1-based) and whether it is
    marked a fragment."""

    language: str
    text: str
    line: int
    fragment: bool


def blocks(path: Path) -> list[Block]:
    """The fenced blocks of a Markdown page, in order."""
    found: list[Block] = []
    lines = path.read_text(encoding="utf-8").splitlines()
    index = 0
    while index < len(lines):
        opening = _FENCE.match(lines[index])
        if not opening:
            index += 1
            continue
        end = index + 1
        while end < len(lines) and lines[end].strip() != "```":
            end += 1
        before = [line.strip() for line in lines[:index] if line.strip()]
        fragment = bool(before) and before[-1] == FRAGMENT
        text = "\n".join(lines[index + 1 : end]) + "\n"
        found.append(Block(opening.group(1), text, index + 2, fragment))
        index = end + 1
    return found


@dataclass(frozen=True)
class Command:
    """One ``$`` command of a console block and the lines the page says it prints."""

    command: str
    expected: list[str]
    line: int

    @property
    def fails(self) -> bool:
        """Whether the command should exit non-zero: a line it shows is an error or a verdict
        other than ok (``tubejoin: error:``, ``FAILED:``, ``invalid:``, ``failed:``,
        ``error:``)."""
        return any(_FAILURE.match(line) for line in self.expected)


def commands(block: Block) -> list[Command]:
    """The commands of a console block, each with its expected lines."""
    found: list[Command] = []
    lines = block.text.rstrip("\n").split("\n")
    index = 0
    while index < len(lines):
        line = lines[index]
        if not line.startswith("$ "):
            raise ValueError(f"line {block.line + index}: output before any '$ ' command")
        command, start = line[2:], index
        while command.endswith("\\") and index + 1 < len(lines):
            index += 1
            command = command[:-1] + lines[index]
        index += 1
        expected = []
        while index < len(lines) and not lines[index].startswith("$ "):
            expected.append(lines[index].rstrip())
            index += 1
        found.append(Command(_PIP.sub("", command), expected, block.line + start))
    return found


def _masked(line: str) -> str:
    return _TIMING.sub("<time> s", line.rstrip())


def _number_matches(shown: str, printed: str) -> bool:
    """Whether ``printed`` is ``shown`` to the digits ``shown`` has, in the same notation."""
    if shown == printed:
        return True
    if ("," in shown) != ("," in printed) or ("e" in shown) != ("e" in printed):
        return False
    mantissa, _, exponent = shown.partition("e")
    printed_mantissa, _, printed_exponent = printed.partition("e")
    if exponent != printed_exponent:
        return False
    decimals = len(mantissa.partition(".")[2])
    value = round(float(printed_mantissa.replace(",", "")), decimals)
    text = f"{value:,.{decimals}f}" if "," in shown else f"{value:.{decimals}f}"
    return text == mantissa


def _elided(shown: str, printed: str) -> str:
    """``shown`` with each word ``...`` (punctuation after it allowed) replaced by the printed
    word in its place, when both lines have as many words."""
    words, printed_words = shown.split(" "), printed.split(" ")
    if "..." not in shown or len(words) != len(printed_words):
        return shown
    for index, word in enumerate(words):
        tail = word[3:]
        if word.startswith("...") and printed_words[index].endswith(tail):
            words[index] = printed_words[index]
    return " ".join(words)


def line_matches(shown: str, printed: str) -> bool:
    """Whether a printed line is the page's line: the same text, numbers to the digits shown,
    timings masked, a word ``...`` standing for any one word."""
    shown, printed = _masked(shown), _masked(printed)
    shown = _elided(shown, printed)
    if _NUMBER.split(shown) != _NUMBER.split(printed):
        return False
    numbers, printed_numbers = _NUMBER.findall(shown), _NUMBER.findall(printed)
    return len(numbers) == len(printed_numbers) and all(
        _number_matches(a, b) for a, b in zip(numbers, printed_numbers, strict=True)
    )


def output_matches(expected: list[str], printed: list[str]) -> bool:
    """Whether printed lines match the page's, ``...`` standing for any number of lines."""
    if not expected:
        return not printed
    if expected[0] == "...":
        return any(output_matches(expected[1:], printed[k:]) for k in range(len(printed) + 1))
    return (
        bool(printed)
        and line_matches(expected[0], printed[0])
        and output_matches(expected[1:], printed[1:])
    )


def printed_lines(block: Block) -> list[str]:
    """The lines a python block shows it prints: its ``# prints: <line>`` comments, in order."""
    found = []
    for line in block.text.splitlines():
        shown = _PRINTS.search(line)
        if shown:
            found.append(shown.group(1).rstrip())
    return found
