# expect: start\.radius: must be a number, got string 'yes'
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: yes}
end: {center: [40, 0, 40], direction: [-1, 0, 0], radius: 10}
