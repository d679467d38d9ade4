# The paper's crossing (SPEC §2): red heading east and blue heading north meet at
# (3, 3) at t = 3. Red has blue on her starboard side: red gives way (Rules 15, 16),
# blue stands on (Rule 17).
name: paper-crossing
grid: {width: 7, height: 7, cell_size: 10}
vessels:
  - {id: red, start: [0, 3], goal: [6, 3], heading: E}
  - {id: blue, start: [3, 0], goal: [3, 6], heading: N}
