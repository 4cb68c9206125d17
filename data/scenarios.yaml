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
  ABCY:
    description: ABC and a yellow cube at D (a colour with no pad and, after wsort teach, no rule)
    mode: all
    cubes:
      - {color: blue, at: A}
      - {color: red, at: B}
      - {color: green, at: C}
      - {color: yellow, at: D}
  teach:
    description: a teaching scene (wsort teach) - one container (a flat mat) per colour, of random size and place outside the recognition area and within reach, a random colour -> container assignment; the demonstrator shows one object per colour; sorting it then sees one cube per colour and a yellow one, never taught
    mode: teach
    colors: [red, green, blue]   # taught, one container each
    unknown: [yellow]            # never taught: wsort sort --rules skips it and reports it
    container_size: [0.07, 0.12] # m, each side of a container drawn from this range
    min_gap: 0.015
    border: 0.02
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
