# expect: end\.radious: unknown key
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end: {center: [40, 0, 40], direction: [-1, 0, 0], radious: 10}
