# expect: keys: \[2, 5\] and \[4, 3\] cross
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10, segments: 16}
end: {center: [0, 0, 40], direction: [0, 0, -1], radius: 10, segments: 24}
keys: [[2, 5], [4, 3]]
