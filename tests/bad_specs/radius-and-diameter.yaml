# expect: start\.diameter: give radius or diameter, not both
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10, diameter: 20}
end: {center: [0, 0, 40], direction: [0, 0, -1], radius: 10}
