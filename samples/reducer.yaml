# A straight reducer from radius 10 down to radius 5 over a length of 30.
name: reducer
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end:   {center: [0, 0, 30], direction: [0, 0, -1], radius: 5}
segments: 64
samples: 32
bias: {kind: linear}
