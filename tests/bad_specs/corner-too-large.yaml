# expect: end\.profile\.corner
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:
  center: [0, 0, 40]
  direction: [0, 0, -1]
  profile: {shape: rectangle, width: 40, height: 24, corner: 13}
