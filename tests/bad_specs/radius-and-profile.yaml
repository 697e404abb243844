# expect: end\.profile: give radius \(a circle\) or profile, not both
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end: {center: [0, 0, 40], direction: [0, 0, -1], radius: 10, profile: {shape: circle, radius: 5}}
