# expect: start\.direction: must be a list of 3 numbers
start: {center: [0, 0, 0], direction: [0, 1], radius: 10}
end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}
