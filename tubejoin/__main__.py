"""``python -m tubejoin``: the same command line as ``tubejoin``."""

from .cli import main

main(prog_name="tubejoin")
