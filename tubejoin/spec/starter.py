"""The commented starter spec written by ``tubejoin init``."""

__all__ = [
    "COMMENT_COLUMN",
    "PARTS_STARTER",
    "PATH_STARTER",
    "STARTERS",
    "STARTER_SPEC",
    "STEPS_STARTER",
    "starter_spec",
]

COMMENT_COLUMN = 24
"""Where the starter spec's end-of-line comments start (0-based)."""

STARTER_SPEC = """\
# A tubejoin spec: two tube end rings and how to join them.
# Build it with:  tubejoin build {filename}
# Reference: docs/spec-reference.md; JSON Schema: `tubejoin schema`.

name: {name}            # [A-Za-z0-9._-]+; default: the file's stem
units: mm               # mm | cm | m | in

# Each `direction` points OUT of its own tube TOWARD the joint.
# Each end is a circle (`radius`, or `diameter`) or a `profile`, in the ring frame
# (u = the seam, v = t x u):
#   profile: {{shape: circle, radius: 10}}                  # or diameter: 20
#   profile: {{shape: ellipse, width: 30, height: 16}}      # width along u
#   profile: {{shape: rectangle, width: 40, height: 24, corner: 3}}   # corner radius, 0 = sharp
#   profile: {{shape: polygon, sides: 6, radius: 12}}       # regular, a vertex on u
#   profile: {{shape: points, points: [[10, 0], [0, 10], [-10, 0], [0, -10]]}}
start:
  center: [0, 0, 0]
  direction: [0, 0, 1]
  radius: 10
  extend: 0             # straight stub behind the ring (>= 0)
  # segments: 64        # this end's own vertex count (default: the top-level segments)
  # wall: 2             # this end's own wall thickness (default: the top-level wall)
end:
  center: [40, 0, 40]
  direction: [-1, 0, 0]
  radius: 10
  extend: 0

segments: 64            # vertices around each ring (>= 3, and >= a profile's sharp corners)
samples: 32             # rings along the joint, both end rings included (>= 2)
# tolerance: 0.05       # largest distance from the smooth surface: chooses the counts not given
# pairing: arclength    # which start vertex each slice joins to which end vertex:
#                       #   arclength (default) | normal (sheet-metal fans) | distance
# keys: [[0, 0]]        # pairs [start vertex, end vertex] the slices must pass through
# seam: [1, 0, 0]       # direction of ring vertex 0 (projected into the start ring's plane)
# twist: 0              # degrees, counter-clockwise about the end tube's travel direction

# Tangent length ("bias") of each slice's hermite spline:
#   linear (default) | exponential | catmull-rom | constant | arc
bias:
  kind: linear
  scale: 1.0
  # exponential: power: 2, mix: 0, reference_length: 3 x mean radius
  # catmull-rom: reach: <length> (default: each slice's own length)
  # constant:    length: <length> (required)

# wall: 2               # hollow joint with this wall thickness at both ends (genus 1)
"""

PATH_STARTER = """\
# A tubejoin run through several rings (a `path` of ports).
# Build it with:  tubejoin build {filename}
# Reference: docs/runs.md; JSON Schema: `tubejoin schema`.

name: {name}
units: mm

# Each `tangent` is the direction of TRAVEL along the path. An interior port without one gets
# the centripetal Catmull-Rom direction; an end port without one the chord to its neighbour.
path:
  - {{center: [0, 0, 0], tangent: [0, 0, 1], radius: 10}}
  - {{center: [0, 0, 60], radius: 10}}
  - {{center: [40, 0, 100], tangent: [1, 0, 0], radius: 10, bias: arc}}   # leaving it
  - {{center: [100, 0, 100], tangent: [1, 0, 0], radius: 10}}
closed: false           # true: the last port joins back to the first (a loop)

segments: 64            # vertices around each ring (>= 3)
samples: 32             # rings along each segment, both end rings included (>= 2)
bias: linear            # linear | exponential | constant | arc (catmull-rom kinks a run)
# wall: 2               # hollow run with this wall thickness (< every radius; not on a loop)
"""

STEPS_STARTER = """\
# A tubejoin run drawn as on a piping isometric: a start ring and turtle `steps`.
# Build it with:  tubejoin build {filename}
# Reference: docs/runs.md; JSON Schema: `tubejoin schema`.

name: {name}
units: mm

start: {{center: [0, 0, 0], direction: [0, 0, 1], radius: 10}}   # direction of travel
steps:
  - straight: 100
  - bend: {{angle: 90, radius: 30, toward: [1, 0, 0]}}   # toward the centre of curvature
  - straight: 50
  - bend: {{angle: 45, radius: 30, roll: 90}}            # or roll the last bend's plane (degrees)
  - reduce: {{length: 40, radius: 6}}                    # a straight joint to a new radius

segments: 64
samples: 32
# wall: 2
"""

PARTS_STARTER = """\
# A tubejoin fitting: the union of runs and joints (here an equal tee).
# Build it with:  tubejoin build {filename}
# Reference: docs/runs.md; JSON Schema: `tubejoin schema`.

name: {name}
units: mm

parts:
  - name: main
    path:
      - {{center: [-60, 0, 0], tangent: [1, 0, 0], radius: 10}}
      - {{center: [60, 0, 0], tangent: [1, 0, 0], radius: 10}}
  - name: branch
    start: {{center: [0, 0, 0], direction: [0, 1, 0], radius: 10}}   # starts inside the main run
    steps: [{{straight: 50}}]

# Top-level segments, samples, bias and wall apply to every part; a part may override them.
segments: 64
samples: 8
wall: 2                 # hollow: the union minus the union of the bores, open at every port
"""

STARTERS = {
    "joint": STARTER_SPEC,
    "path": PATH_STARTER,
    "steps": STEPS_STARTER,
    "parts": PARTS_STARTER,
}
"""The starter spec of each form ``tubejoin init --form`` writes."""


def starter_spec(name: str, filename: str, template: str = STARTER_SPEC) -> str:
    """``template`` (a value of :data:`STARTERS`) for a joint ``name`` in ``filename``, the
    comment after ``name:`` kept in the column of the others whatever the name's length."""
    lines = template.format(name=name, filename=filename).split("\n")
    for index, line in enumerate(lines):
        if line.startswith("name: ") and " #" in line:
            code, comment = line.split(" #", 1)
            lines[index] = f"{code.rstrip().ljust(COMMENT_COLUMN - 1)} #{comment}"
    return "\n".join(lines)
