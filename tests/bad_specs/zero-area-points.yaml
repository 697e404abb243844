# expect: end\.profile\.points: 
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:
  center: [0, 0, 40]
  direction: [0, 0, -1]
  profile: {shape: points, points: [[0, 0], [10, 0], [20, 0]]}
