# Object placements. mode: all (every object present at the start), sequential (the next one appears at its
# place once the previous one has left the recognition area), random (count objects at random poses, from the
# seed), pile (count objects dropped in physics into a container or the recognition area, from the seed).
# An object's kind is one of data/cell.yaml's (default: cube); containers: the cell's containers on the table.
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
  shapes:
    description: red cubes and red balls in the recognition area (sort by shape, e.g. data/rules/shapes.yaml)
    mode: random
    count: 4
    colors: [red]
    kinds: [cube, ball]
    min_gap: 0.02
    containers: [bin_a, bin_b]
  pile:
    description: objects dropped on one another; the iiwa's 8 balls in the 380 x 230 mm container
    mode: pile
    count: 8
    colors: [red, green, blue]   # a bin each (data/rules/pile.yaml)
    kinds: [cube]
    drop_height: 0.005
    robots:
      iiwa14: {kinds: [ball], container: pile, containers: [pile, bin_a, bin_b, bin_c]}
