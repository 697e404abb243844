# A PVC reducer with two sockets: 40 mm pipe into the bottom, 32 mm pipe into the top, each
# seated against a 2 mm stop, 0.3 mm clearance, 1 mm lead-ins, a 3 mm wall. Genus 1.
name: pvc-socket-reducer
start:
  center: [0, 0, 0]
  direction: [0, 0, 1]
  fit: {socket: 40, clearance: 0.3, depth: 30, stop: 2, chamfer: 1}
end:
  center: [0, 0, 30]
  direction: [0, 0, -1]
  fit: {socket: 32, clearance: 0.3, depth: 25, stop: 2, chamfer: 1}
wall: 3
segments: 96
samples: 16
