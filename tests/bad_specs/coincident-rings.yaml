# expect: end\.center: coincides with start\.center
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end: {center: [0, 0, 0], direction: [-1, 0, 0], radius: 10}
