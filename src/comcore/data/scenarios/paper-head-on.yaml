# The paper's head-on (SPEC §2): red and blue on reciprocal courses along row 3
# of the 7×7 lake grid meet at (3, 3) at t = 3. Both alter to starboard (Rule 14).
name: paper-head-on
grid: {width: 7, height: 7, cell_size: 10}
vessels:
  - {id: red, start: [0, 3], goal: [6, 3], heading: E}
  - {id: blue, start: [6, 3], goal: [0, 3], heading: W}
