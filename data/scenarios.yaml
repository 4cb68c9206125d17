# Cube placements. mode: all (every cube present at the start), sequential (the next cube appears at its
# place once the previous one has left the recognition area), random (count cubes at random poses, from the seed).
version: 1
scenarios:
  ABC:
    description: blue at A, red at B, green at C
    mode: all
    cubes:
      - {color: blue, at: A}
      - {color: red, at: B}
      - {color: green, at: C}
  BCD:
    description: blue at B, red at C, green at D
    mode: all
    cubes:
      - {color: blue, at: B}
      - {color: red, at: C}
      - {color: green, at: D}
  E:
    description: blue, red, green placed at E one at a time
    mode: sequential
    cubes:
      - {color: blue, at: E}
      - {color: red, at: E}
      - {color: green, at: E}
  random:
    description: N cubes of random colour and yaw inside the recognition area, not touching
    mode: random
    count: 3
    colors: [red, green, blue]
    min_gap: 0.015               # m between cube footprints (bounding circles)
    border: 0.02                 # m kept clear inside the recognition area's edge
  pair:
    description: two red cubes touching side by side (no grasp fits between them; singulated by a push)
    mode: all
    cubes:
      - {color: red, xy: [0.22, -0.01]}
      - {color: red, xy: [0.22, 0.01]}
  L:
    description: three cubes touching in an L (singulated by pushes)
    mode: all
    cubes:
      - {color: blue, xy: [0.22, 0.0]}
      - {color: green, xy: [0.24, 0.0]}
      - {color: red, xy: [0.22, 0.02]}
