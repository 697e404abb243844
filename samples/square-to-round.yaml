# An HVAC square-to-round transition: a 120 mm square duct into a Ø100 mm round one, in 1.5 mm
# sheet, with 20 mm collars. `normal` pairing fans each flat side to the circle point facing it
# and each corner to a quarter of the circle — the sheet-metal triangulation, whose flat faces
# stay (nearly) developable. Hollow, so genus 1.
name: square-to-round
start:
  center: [0, 0, 0]
  direction: [0, 0, 1]
  profile: {shape: rectangle, width: 120, height: 120}
  extend: 20
end:
  center: [0, 0, 150]
  direction: [0, 0, -1]
  diameter: 100
  extend: 20
segments: 96
samples: 24
pairing: normal
wall: 1.5
