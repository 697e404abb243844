# expect: end\.profile\.points: the polygon intersects itself
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:
  center: [0, 0, 40]
  direction: [0, 0, -1]
  profile: {shape: points, points: [[10, 10], [-10, -10], [10, -10], [-10, 10]]}
