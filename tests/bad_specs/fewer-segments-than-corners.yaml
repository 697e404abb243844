# expect: end\.profile: segments 3 is fewer than the 6 vertices a polygon with 6 sharp corners needs$
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:
  center: [0, 0, 40]
  direction: [0, 0, -1]
  profile: {shape: polygon, sides: 6, radius: 10}
segments: 3
