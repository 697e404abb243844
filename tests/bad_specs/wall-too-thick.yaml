# expect: wall: must be smaller than both radii
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}
wall: 10
