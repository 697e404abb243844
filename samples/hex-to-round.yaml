# A hexagonal bar (24 mm across the corners) turning through 90° into a round Ø20 mm tube, with
# a constant bend radius (`arc` bias). Every hexagon corner is a mesh vertex.
name: hex-to-round
start:
  center: [0, 0, 0]
  direction: [0, 0, 1]
  profile: {shape: polygon, sides: 6, diameter: 24}
end:
  center: [40, 0, 40]
  direction: [-1, 0, 0]
  diameter: 20
segments: 72
samples: 32
bias: arc
