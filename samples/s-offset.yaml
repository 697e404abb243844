# An S-offset: two parallel tubes, offset sideways by 30, joined smoothly, with straight
# 15-long sleeves on both ends. The end tube continues along +z, so its `direction`
# (out of the end tube, toward the joint) is -z.
name: s-offset
start: {center: [0, 0, 0], direction: [0, 0, 1], radius: 8, extend: 15}
end:   {center: [30, 0, 60], direction: [0, 0, -1], radius: 8, extend: 15}
segments: 64
samples: 40
