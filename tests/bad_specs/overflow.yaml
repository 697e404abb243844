# expect: overflows \(non-finite vertices\)
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 1e300}
end: {center: [1e308, 0, 1e308], direction: [-1, 0, 0], radius: 1e300}
segments: 8
samples: 4
