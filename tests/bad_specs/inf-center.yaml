# expect: start\.center\[1\]: must be finite, got inf
start: {center: [0, .inf, 0], direction: [0, 0, 1], radius: 10}
end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}
