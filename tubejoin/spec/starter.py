"""The commented starter spec written by ``tubejoin init``."""

STARTER_SPEC = """\
# A tubejoin spec: two tube end rings and how to join them.
# Build it with:  tubejoin build {filename}
# Reference: README.md, "Spec reference"; JSON Schema: `tubejoin schema`.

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
