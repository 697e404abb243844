# A pipe run drawn as on a piping isometric: straight lengths and four bends of bend radius 30
# in two planes (roll turns the bend plane about the pipe), with a reducer at the end.
name: pipe-run
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
steps:
  - straight: 80
  - bend: {angle: 90, radius: 30, toward: [1, 0, 0]}
  - straight: 60
  - bend: {angle: 90, radius: 30, roll: 90}
  - straight: 60
  - bend: {angle: 90, radius: 30, roll: -90}
  - straight: 40
  - bend: {angle: 45, radius: 30, roll: 90}
  - straight: 50
  - reduce: {length: 30, radius: 6}
segments: 64
samples: 24
