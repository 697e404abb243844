# expect: segments: 4000 segments × 4000 samples make 16,000,002 vertices, more than the cap of 12,000,000 \(raise it with --max-vertices\)
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}
segments: 4000
samples: 4000
