# An oval exhaust pipe (60 × 30 mm) into a round Ø40 mm one, offset 15 mm sideways over 100 mm:
# an S-shaped transition. The default `arclength` pairing joins points at equal fractions of
# each outline's length from the seam.
name: oval-to-round
start:
  center: [0, 0, 0]
  direction: [0, 0, 1]
  profile: {shape: ellipse, width: 60, height: 30}
end:
  center: [15, 0, 100]
  direction: [0, 0, -1]
  diameter: 40
segments: 96
samples: 32
