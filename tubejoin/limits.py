"""Default resource limits, in a module without imports so the command line can show them."""

MAX_VERTICES = 12_000_000
"""Default cap on a joint's vertex count, checked before anything is allocated
(``--max-vertices`` raises it). Building and fully checking a joint peaks at about 870 bytes per
vertex (measured up to 8M vertices: 6.8 GiB), so 12M vertices take about 10 GiB — within a 24 GiB
machine with room to spare; the memory actually available is checked too
(:mod:`tubejoin.checks.memory`)."""

MAX_FILE_BYTES = 1 << 20
"""Spec files larger than this (1 MiB) are refused before they are parsed."""

MAX_DEPTH = 16
"""Deepest nesting of mappings and lists accepted in a spec file."""

MAX_PAIRING_CELLS = 1 << 26
"""Largest ``n0 × n1`` table the pairing of two rings of different vertex counts may fill
(about 0.5 GB of costs)."""
