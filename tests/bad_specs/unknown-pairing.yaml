# expect: pairing: must be one of arclength, normal, distance; got string 'normals' \(did you mean 'normal'\?\)
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 10}
end: {center: [0, 0, 40], direction: [0, 0, -1], radius: 10}
pairing: normals
