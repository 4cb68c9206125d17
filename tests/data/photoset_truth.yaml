# photo-like test set (tests/photoset.py): top-face centres [px] per scene
seed: 14
scenes:
- scene: grey-0
  kind: grey
  colours: [red, green, blue]
  camera_height_m: 0.37058
  cubes:
  - {color: red, u: 486.739, v: 232.595, visible: true}
  - {color: blue, u: 153.422, v: 310.275, visible: true}
  - {color: green, u: 246.763, v: 183.97, visible: true}
  - {color: green, u: 115.839, v: 222.986, visible: true}
  - {color: green, u: 326.961, v: 176.879, visible: true}
  - {color: blue, u: 421.209, v: 221.235, visible: true}
  - {color: red, u: 182.885, v: 234.883, visible: true}
  - {color: red, u: 354.406, v: 255.592, visible: true}
- scene: grey-1
  kind: grey
  colours: [red, green, blue]
  camera_height_m: 0.35934
  cubes:
  - {color: green, u: 333.405, v: 181.517, visible: true}
  - {color: green, u: 510.356, v: 355.651, visible: true}
  - {color: blue, u: 259.405, v: 250.935, visible: true}
  - {color: red, u: 217.227, v: 299.546, visible: true}
  - {color: red, u: 185.249, v: 184.568, visible: true}
  - {color: red, u: 326.788, v: 313.98, visible: true}
  - {color: green, u: 390.326, v: 259.025, visible: true}
  - {color: blue, u: 410.288, v: 195.348, visible: true}
- scene: grey-2
  kind: grey
  colours: [red, green, blue]
  camera_height_m: 0.36865
  cubes:
  - {color: green, u: 263.481, v: 125.86, visible: true}
  - {color: green, u: 399.936, v: 267.331, visible: true}
  - {color: red, u: 123.079, v: 224.945, visible: true}
  - {color: red, u: 476.981, v: 320.105, visible: true}
  - {color: blue, u: 349.664, v: 329.97, visible: true}
  - {color: red, u: 360.52, v: 193.528, visible: true}
  - {color: green, u: 454.939, v: 197.155, visible: true}
  - {color: blue, u: 186.054, v: 205.969, visible: true}
- scene: grey-3
  kind: grey
  colours: [red, green, blue]
  camera_height_m: 0.37002
  cubes:
  - {color: red, u: 302.866, v: 222.011, visible: true}
  - {color: red, u: 350.504, v: 344.705, visible: true}
  - {color: green, u: 389.45, v: 289.368, visible: true}
  - {color: blue, u: 220.967, v: 213.788, visible: true}
  - {color: green, u: 387.442, v: 180.403, visible: true}
- scene: white-cold-0
  kind: white-cold
  colours: [red, green, blue]
  camera_height_m: 0.36133
  cubes:
  - {color: red, u: 213.446, v: 261.672, visible: true}
  - {color: red, u: 292.922, v: 193.425, visible: true}
  - {color: blue, u: 163.421, v: 154.343, visible: true}
  - {color: green, u: 463.994, v: 278.881, visible: true}
  - {color: red, u: 371.772, v: 345.096, visible: true}
  - {color: blue, u: 254.968, v: 318.759, visible: true}
  - {color: green, u: 397.205, v: 264.354, visible: true}
  - {color: green, u: 147.804, v: 301.182, visible: true}
- scene: white-cold-1
  kind: white-cold
  colours: [red, green, blue]
  camera_height_m: 0.36071
  cubes:
  - {color: green, u: 517.144, v: 332.774, visible: true}
  - {color: green, u: 397.758, v: 270.074, visible: true}
  - {color: blue, u: 453.452, v: 320.095, visible: true}
  - {color: red, u: 467.51, v: 242.691, visible: true}
  - {color: red, u: 316.641, v: 310.443, visible: true}
  - {color: blue, u: 152.336, v: 238.07, visible: true}
- scene: white-cold-2
  kind: white-cold
  colours: [red, green, blue]
  camera_height_m: 0.37452
  cubes:
  - {color: red, u: 168.824, v: 327.369, visible: true}
  - {color: blue, u: 374.654, v: 131.469, visible: true}
  - {color: red, u: 481.035, v: 178.366, visible: true}
  - {color: green, u: 168.099, v: 114.739, visible: true}
  - {color: green, u: 454.307, v: 328.434, visible: true}
- scene: white-cold-3
  kind: white-cold
  colours: [red, green, blue]
  camera_height_m: 0.36583
  cubes:
  - {color: red, u: 398.908, v: 354.304, visible: true}
  - {color: red, u: 152.358, v: 209.25, visible: true}
  - {color: green, u: 503.333, v: 344.847, visible: true}
  - {color: blue, u: 326.916, v: 279.726, visible: true}
  - {color: green, u: 209.45, v: 268.167, visible: true}
  - {color: red, u: 494.882, v: 127.085, visible: true}
  - {color: blue, u: 423.584, v: 252.031, visible: true}
- scene: wood-warm-0
  kind: wood-warm
  colours: [red, green, blue]
  camera_height_m: 0.36642
  cubes:
  - {color: red, u: 378.967, v: 221.371, visible: true}
  - {color: blue, u: 447.273, v: 279.767, visible: true}
  - {color: red, u: 328.758, v: 335.747, visible: true}
  - {color: blue, u: 205.935, v: 198.12, visible: true}
  - {color: green, u: 275.409, v: 259.27, visible: true}
  - {color: green, u: 521.63, v: 246.463, visible: true}
- scene: wood-warm-1
  kind: wood-warm
  colours: [red, green, blue]
  camera_height_m: 0.37532
  cubes:
  - {color: blue, u: 217.103, v: 269.648, visible: true}
  - {color: red, u: 487.875, v: 355.986, visible: true}
  - {color: red, u: 133.332, v: 223.845, visible: true}
  - {color: green, u: 482.275, v: 229.207, visible: true}
  - {color: green, u: 516.433, v: 301.228, visible: true}
  - {color: blue, u: 353.557, v: 227.328, visible: true}
  - {color: red, u: 177.265, v: 314.359, visible: true}
- scene: wood-warm-2
  kind: wood-warm
  colours: [red, green, blue]
  camera_height_m: 0.36887
  cubes:
  - {color: blue, u: 159.496, v: 323.981, visible: true}
  - {color: red, u: 433.017, v: 302.734, visible: true}
  - {color: green, u: 253.283, v: 251.744, visible: true}
  - {color: blue, u: 192.214, v: 193.902, visible: true}
  - {color: red, u: 323.741, v: 168.206, visible: true}
  - {color: red, u: 491.852, v: 253.414, visible: true}
  - {color: green, u: 127.582, v: 226.142, visible: true}
  - {color: green, u: 129.656, v: 132.117, visible: true}
- scene: wood-warm-3
  kind: wood-warm
  colours: [red, green, blue]
  camera_height_m: 0.3737
  cubes:
  - {color: blue, u: 366.798, v: 184.718, visible: true}
  - {color: green, u: 421.003, v: 239.917, visible: true}
  - {color: red, u: 434.456, v: 326.884, visible: true}
  - {color: red, u: 198.363, v: 144.288, visible: true}
  - {color: green, u: 331.829, v: 324.575, visible: true}
  - {color: red, u: 139.649, v: 258.579, visible: true}
  - {color: blue, u: 505.544, v: 241.045, visible: true}
- scene: green-mat-0
  kind: green-mat
  colours: [red, green, blue]
  camera_height_m: 0.36842
  cubes:
  - {color: red, u: 422.352, v: 187.252, visible: true}
  - {color: red, u: 395.963, v: 337.836, visible: true}
  - {color: green, u: 459.269, v: 308.438, visible: true}
  - {color: green, u: 530.777, v: 343.244, visible: true}
  - {color: blue, u: 208.594, v: 344.334, visible: true}
  - {color: red, u: 164.681, v: 291.841, visible: true}
  - {color: blue, u: 502.79, v: 217.249, visible: true}
- scene: green-mat-1
  kind: green-mat
  colours: [red, green, blue]
  camera_height_m: 0.36742
  cubes:
  - {color: green, u: 378.307, v: 223.115, visible: true}
  - {color: red, u: 485.148, v: 168.362, visible: true}
  - {color: red, u: 392.611, v: 350.231, visible: true}
  - {color: green, u: 131.399, v: 184.171, visible: true}
  - {color: blue, u: 409.125, v: 132.769, visible: true}
  - {color: blue, u: 340.801, v: 136.402, visible: true}
- scene: green-mat-2
  kind: green-mat
  colours: [red, green, blue]
  camera_height_m: 0.36822
  cubes:
  - {color: blue, u: 177.21, v: 170.556, visible: true}
  - {color: red, u: 433.215, v: 147.336, visible: true}
  - {color: blue, u: 131.205, v: 336.443, visible: true}
  - {color: green, u: 291.539, v: 177.382, visible: true}
  - {color: green, u: 509.746, v: 187.425, visible: true}
  - {color: red, u: 396.439, v: 357.342, visible: true}
  - {color: red, u: 284.751, v: 324.257, visible: true}
- scene: green-mat-3
  kind: green-mat
  colours: [red, green, blue]
  camera_height_m: 0.36206
  cubes:
  - {color: red, u: 259.143, v: 149.861, visible: true}
  - {color: green, u: 261.992, v: 257.584, visible: true}
  - {color: red, u: 507.834, v: 188.495, visible: true}
  - {color: blue, u: 356.529, v: 299.273, visible: true}
  - {color: blue, u: 91.578, v: 137.459, visible: true}
  - {color: green, u: 307.095, v: 115.027, visible: true}
  - {color: green, u: 136.703, v: 194.303, visible: true}
  - {color: red, u: 416.749, v: 196.893, visible: true}
- scene: gradient-shadow-0
  kind: gradient-shadow
  colours: [red, green, blue]
  camera_height_m: 0.3621
  cubes:
  - {color: red, u: 261.2, v: 172.676, visible: true}
  - {color: green, u: 470.677, v: 267.215, visible: true}
  - {color: green, u: 423.774, v: 180.278, visible: true}
  - {color: red, u: 292.657, v: 284.216, visible: true}
  - {color: blue, u: 499.717, v: 371.11, visible: true}
  - {color: red, u: 158.793, v: 315.445, visible: true}
  - {color: blue, u: 344.404, v: 135.405, visible: true}
- scene: gradient-shadow-1
  kind: gradient-shadow
  colours: [red, green, blue]
  camera_height_m: 0.37556
  cubes:
  - {color: green, u: 303.637, v: 332.942, visible: true}
  - {color: green, u: 163.927, v: 263.169, visible: true}
  - {color: blue, u: 191.564, v: 188.728, visible: true}
  - {color: blue, u: 379.153, v: 198.471, visible: true}
  - {color: red, u: 494.69, v: 305.18, visible: true}
  - {color: red, u: 159.118, v: 141.446, visible: true}
  - {color: red, u: 421.748, v: 328.312, visible: true}
- scene: gradient-shadow-2
  kind: gradient-shadow
  colours: [red, green, blue]
  camera_height_m: 0.3586
  cubes:
  - {color: blue, u: 481.082, v: 254.758, visible: true}
  - {color: green, u: 197.639, v: 154.691, visible: true}
  - {color: green, u: 448.397, v: 314.704, visible: true}
  - {color: red, u: 372.921, v: 307.89, visible: true}
  - {color: red, u: 494.854, v: 129.406, visible: true}
- scene: gradient-shadow-3
  kind: gradient-shadow
  colours: [red, green, blue]
  camera_height_m: 0.36616
  cubes:
  - {color: blue, u: 288.146, v: 265.929, visible: true}
  - {color: blue, u: 427.866, v: 166.759, visible: true}
  - {color: red, u: 204.607, v: 345.624, visible: true}
  - {color: green, u: 477.251, v: 258.753, visible: true}
  - {color: green, u: 339.616, v: 179.74, visible: true}
  - {color: red, u: 168.581, v: 158.556, visible: true}
- scene: dim-0
  kind: dim
  colours: [red, green, blue]
  camera_height_m: 0.35718
  cubes:
  - {color: green, u: 293.718, v: 181.422, visible: true}
  - {color: blue, u: 205.703, v: 250.717, visible: true}
  - {color: red, u: 441.483, v: 260.199, visible: true}
  - {color: red, u: 167.195, v: 338.065, visible: true}
  - {color: green, u: 464.044, v: 346.664, visible: true}
- scene: dim-1
  kind: dim
  colours: [red, green, blue]
  camera_height_m: 0.36431
  cubes:
  - {color: green, u: 159.193, v: 191.022, visible: true}
  - {color: green, u: 502.114, v: 341.033, visible: true}
  - {color: red, u: 486.83, v: 171.069, visible: true}
  - {color: blue, u: 364.147, v: 170.704, visible: true}
  - {color: blue, u: 236.119, v: 338.176, visible: true}
  - {color: red, u: 314.096, v: 230.394, visible: true}
  - {color: red, u: 336.012, v: 307.429, visible: true}
  - {color: green, u: 207.904, v: 225.398, visible: true}
- scene: dim-2
  kind: dim
  colours: [red, green, blue]
  camera_height_m: 0.37167
  cubes:
  - {color: green, u: 202.467, v: 333.414, visible: true}
  - {color: red, u: 250.167, v: 220.906, visible: true}
  - {color: green, u: 175.322, v: 164.264, visible: true}
  - {color: red, u: 298.341, v: 327.146, visible: true}
  - {color: blue, u: 463.561, v: 190.53, visible: true}
  - {color: blue, u: 399.529, v: 319.011, visible: true}
  - {color: red, u: 108.952, v: 352.529, visible: true}
  - {color: green, u: 475.871, v: 133.154, visible: true}
- scene: dim-3
  kind: dim
  colours: [red, green, blue]
  camera_height_m: 0.36952
  cubes:
  - {color: green, u: 200.849, v: 233.554, visible: true}
  - {color: blue, u: 164.897, v: 344.539, visible: true}
  - {color: green, u: 451.491, v: 293.427, visible: true}
  - {color: red, u: 374.251, v: 249.631, visible: true}
  - {color: red, u: 102.778, v: 215.63, visible: true}
  - {color: blue, u: 480.939, v: 174.195, visible: true}
  - {color: green, u: 285.575, v: 181.334, visible: true}
  - {color: red, u: 393.722, v: 168.737, visible: true}
- scene: jpeg-blur-0
  kind: jpeg-blur
  colours: [red, green, blue]
  camera_height_m: 0.36023
  cubes:
  - {color: green, u: 367.412, v: 331.069, visible: true}
  - {color: green, u: 213.357, v: 295.108, visible: true}
  - {color: red, u: 431.722, v: 278.206, visible: true}
  - {color: red, u: 465.808, v: 342.669, visible: true}
  - {color: blue, u: 143.789, v: 348.529, visible: true}
  - {color: blue, u: 205.739, v: 211.439, visible: true}
  - {color: red, u: 274.442, v: 343.912, visible: true}
  - {color: green, u: 345.488, v: 248.439, visible: true}
- scene: jpeg-blur-1
  kind: jpeg-blur
  colours: [red, green, blue]
  camera_height_m: 0.367
  cubes:
  - {color: blue, u: 452.52, v: 325.328, visible: true}
  - {color: green, u: 137.435, v: 210.446, visible: true}
  - {color: green, u: 321.616, v: 158.68, visible: true}
  - {color: red, u: 488.899, v: 204.696, visible: true}
  - {color: red, u: 343.27, v: 252.778, visible: true}
  - {color: red, u: 201.599, v: 329.281, visible: true}
  - {color: blue, u: 411.573, v: 238.133, visible: true}
- scene: jpeg-blur-2
  kind: jpeg-blur
  colours: [red, green, blue]
  camera_height_m: 0.36792
  cubes:
  - {color: blue, u: 440.312, v: 326.973, visible: true}
  - {color: green, u: 414.315, v: 157.737, visible: true}
  - {color: green, u: 476.178, v: 256.591, visible: true}
  - {color: red, u: 153.476, v: 303.195, visible: true}
  - {color: red, u: 127.367, v: 163.441, visible: true}
- scene: jpeg-blur-3
  kind: jpeg-blur
  colours: [red, green, blue]
  camera_height_m: 0.36904
  cubes:
  - {color: green, u: 299.802, v: 182.177, visible: true}
  - {color: red, u: 212.947, v: 178.474, visible: true}
  - {color: green, u: 148.007, v: 326.245, visible: true}
  - {color: blue, u: 298.569, v: 319.186, visible: true}
  - {color: red, u: 156.602, v: 252.831, visible: true}
  - {color: red, u: 419.379, v: 266.437, visible: true}
  - {color: blue, u: 473.11, v: 229.868, visible: true}
- scene: distractors-0
  kind: distractors
  colours: [red, green, blue]
  camera_height_m: 0.36044
  cubes:
  - {color: red, u: 398.054, v: 290.847, visible: true}
  - {color: red, u: 355.771, v: 225.821, visible: true}
  - {color: green, u: 415.97, v: 151.998, visible: true}
  - {color: blue, u: 266.218, v: 225.135, visible: true}
  - {color: blue, u: 504.629, v: 109.597, visible: true}
  - {color: green, u: 127.633, v: 293.557, visible: true}
- scene: distractors-1
  kind: distractors
  colours: [red, green, blue]
  camera_height_m: 0.36808
  cubes:
  - {color: blue, u: 345.239, v: 170.521, visible: true}
  - {color: red, u: 359.633, v: 254.701, visible: true}
  - {color: green, u: 212.96, v: 211.016, visible: true}
  - {color: blue, u: 134.359, v: 306.87, visible: true}
  - {color: red, u: 503.749, v: 195.341, visible: true}
  - {color: green, u: 130.39, v: 172.977, visible: true}
- scene: distractors-2
  kind: distractors
  colours: [red, green, blue]
  camera_height_m: 0.36762
  cubes:
  - {color: red, u: 481.142, v: 209.998, visible: true}
  - {color: blue, u: 515.982, v: 145.328, visible: true}
  - {color: green, u: 242.238, v: 160.846, visible: true}
  - {color: red, u: 317.352, v: 361.941, visible: true}
  - {color: red, u: 366.45, v: 217.831, visible: true}
  - {color: green, u: 133.635, v: 204.62, visible: true}
  - {color: blue, u: 400.099, v: 309.365, visible: true}
- scene: distractors-3
  kind: distractors
  colours: [red, green, blue]
  camera_height_m: 0.35616
  cubes:
  - {color: blue, u: 141.28, v: 312.049, visible: true}
  - {color: red, u: 508.648, v: 153.924, visible: true}
  - {color: green, u: 234.68, v: 136.961, visible: true}
  - {color: green, u: 209.716, v: 332.086, visible: true}
  - {color: red, u: 277.262, v: 233.015, visible: true}
- scene: touching-0
  kind: touching
  colours: [red, green, blue]
  camera_height_m: 0.36817
  cubes:
  - {color: green, u: 284.159, v: 167.198, visible: true}
  - {color: green, u: 279.162, v: 135.513, visible: true}
  - {color: red, u: 154.603, v: 147.727, visible: true}
  - {color: red, u: 124.533, v: 135.919, visible: true}
  - {color: red, u: 230.95, v: 234.67, visible: true}
  - {color: red, u: 199.218, v: 230.851, visible: true}
  - {color: blue, u: 188.833, v: 332.863, visible: true}
  - {color: blue, u: 350.791, v: 195.15, visible: true}
  - {color: blue, u: 297.371, v: 279.597, visible: true}
- scene: touching-1
  kind: touching
  colours: [red, green, blue]
  camera_height_m: 0.35813
  cubes:
  - {color: green, u: 298.732, v: 234.446, visible: true}
  - {color: green, u: 265.575, v: 230.123, visible: true}
  - {color: green, u: 294.408, v: 267.603, visible: true}
  - {color: red, u: 311.014, v: 157.251, visible: true}
  - {color: red, u: 280.7, v: 144.351, visible: true}
  - {color: red, u: 450.363, v: 215.401, visible: true}
  - {color: red, u: 439.573, v: 184.171, visible: true}
  - {color: red, u: 428.783, v: 152.94, visible: true}
  - {color: blue, u: 438.644, v: 311.253, visible: true}
  - {color: blue, u: 119.51, v: 163.291, visible: true}
- scene: touching-2
  kind: touching
  colours: [red, green, blue]
  camera_height_m: 0.37392
  cubes:
  - {color: blue, u: 466.64, v: 258.771, visible: true}
  - {color: blue, u: 453.68, v: 229.769, visible: true}
  - {color: blue, u: 437.639, v: 271.731, visible: true}
  - {color: green, u: 150.985, v: 176.045, visible: true}
  - {color: green, u: 144.984, v: 144.966, visible: true}
  - {color: green, u: 119.905, v: 182.046, visible: true}
  - {color: red, u: 243.715, v: 219.64, visible: true}
  - {color: red, u: 237.022, v: 188.912, visible: true}
  - {color: green, u: 216.688, v: 290.525, visible: true}
- scene: touching-3
  kind: touching
  colours: [red, green, blue]
  camera_height_m: 0.37487
  cubes:
  - {color: red, u: 170.994, v: 234.854, visible: true}
  - {color: red, u: 147.892, v: 213.688, visible: true}
  - {color: blue, u: 317.212, v: 289.408, visible: true}
  - {color: blue, u: 293.895, v: 268.565, visible: true}
  - {color: green, u: 418.036, v: 270.898, visible: true}
  - {color: green, u: 415.471, v: 239.656, visible: true}
  - {color: green, u: 386.793, v: 273.463, visible: true}
  - {color: blue, u: 414.517, v: 334.232, visible: true}
  - {color: green, u: 380.553, v: 155.11, visible: true}
  - {color: red, u: 212.253, v: 152.849, visible: true}
  - {color: blue, u: 287.016, v: 158.318, visible: true}
- scene: covered-0
  kind: covered
  colours: [red, green]
  camera_height_m: 0.36536
  cubes:
  - {color: blue, u: 181.327, v: 244.713, visible: false}
  - {color: green, u: 478.849, v: 330.877, visible: true}
  - {color: red, u: 172.798, v: 330.405, visible: true}
  - {color: green, u: 382.203, v: 153.702, visible: true}
  - {color: green, u: 493.182, v: 200.985, visible: false}
  - {color: red, u: 468.996, v: 268.127, visible: true}
  - {color: red, u: 225.392, v: 304.205, visible: true}
  - {color: blue, u: 255.743, v: 237.516, visible: false}
- scene: covered-1
  kind: covered
  colours: [red, green, blue]
  camera_height_m: 0.37015
  cubes:
  - {color: blue, u: 446.057, v: 351.565, visible: false}
  - {color: red, u: 361.236, v: 298.291, visible: true}
  - {color: red, u: 254.691, v: 166.353, visible: true}
  - {color: green, u: 123.798, v: 313.752, visible: true}
  - {color: blue, u: 210.322, v: 325.468, visible: true}
  - {color: green, u: 331.944, v: 202.101, visible: true}
  - {color: red, u: 438.707, v: 250.532, visible: false}
- scene: covered-2
  kind: covered
  colours: [red, green, blue]
  camera_height_m: 0.35684
  cubes:
  - {color: red, u: 405.697, v: 243.647, visible: true}
  - {color: blue, u: 352.134, v: 132.962, visible: false}
  - {color: red, u: 248.689, v: 176.695, visible: true}
  - {color: green, u: 517.397, v: 349.409, visible: true}
  - {color: green, u: 403.206, v: 345.307, visible: false}
  - {color: blue, u: 472.09, v: 259.609, visible: true}
- scene: covered-3
  kind: covered
  colours: [red, green, blue]
  camera_height_m: 0.37303
  cubes:
  - {color: green, u: 274.282, v: 247.037, visible: false}
  - {color: red, u: 448.481, v: 156.288, visible: true}
  - {color: blue, u: 371.033, v: 175.449, visible: true}
  - {color: green, u: 204.356, v: 321.316, visible: false}
  - {color: red, u: 402.336, v: 291.557, visible: true}
  - {color: red, u: 315.873, v: 355.104, visible: true}
  - {color: blue, u: 308.499, v: 195.472, visible: false}
  - {color: green, u: 173.36, v: 269.193, visible: true}
- scene: crowded-0
  kind: crowded
  colours: [red, green, blue]
  camera_height_m: 0.37578
  cubes:
  - {color: green, u: 504.518, v: 232.568, visible: true}
  - {color: red, u: 181.918, v: 344.52, visible: true}
  - {color: blue, u: 229.495, v: 245.406, visible: true}
  - {color: blue, u: 375.753, v: 169.284, visible: true}
  - {color: blue, u: 264.756, v: 340.497, visible: true}
  - {color: green, u: 236.443, v: 143.173, visible: true}
  - {color: red, u: 412.211, v: 292.278, visible: true}
  - {color: green, u: 437.492, v: 220.295, visible: true}
  - {color: red, u: 335.895, v: 321.691, visible: true}
  - {color: red, u: 452.001, v: 156.228, visible: true}
  - {color: blue, u: 165.861, v: 153.021, visible: true}
  - {color: green, u: 322.593, v: 217.746, visible: true}
- scene: crowded-1
  kind: crowded
  colours: [red, green, blue]
  camera_height_m: 0.35943
  cubes:
  - {color: green, u: 510.801, v: 359.072, visible: true}
  - {color: green, u: 250.678, v: 265.415, visible: true}
  - {color: blue, u: 308.695, v: 143.858, visible: true}
  - {color: red, u: 397.073, v: 290.093, visible: true}
  - {color: blue, u: 500.654, v: 279.605, visible: true}
  - {color: green, u: 436.939, v: 179.281, visible: true}
  - {color: blue, u: 225.162, v: 137.908, visible: true}
  - {color: red, u: 147.693, v: 139.754, visible: true}
  - {color: red, u: 174.201, v: 252.161, visible: true}
  - {color: green, u: 288.918, v: 342.448, visible: true}
  - {color: blue, u: 181.503, v: 331.604, visible: true}
  - {color: red, u: 522.562, v: 182.946, visible: true}
- scene: crowded-2
  kind: crowded
  colours: [red, green, blue]
  camera_height_m: 0.37296
  cubes:
  - {color: red, u: 292.8, v: 218.197, visible: true}
  - {color: green, u: 361.733, v: 245.413, visible: true}
  - {color: blue, u: 457.86, v: 231.293, visible: true}
  - {color: red, u: 338.056, v: 324.633, visible: true}
  - {color: green, u: 199.961, v: 211.216, visible: true}
  - {color: blue, u: 533.35, v: 129.491, visible: true}
  - {color: blue, u: 286.703, v: 132.579, visible: true}
  - {color: green, u: 206.914, v: 136.257, visible: true}
  - {color: red, u: 456.908, v: 328.31, visible: true}
  - {color: red, u: 510.966, v: 301.962, visible: true}
  - {color: green, u: 131.88, v: 275.029, visible: true}
  - {color: blue, u: 405.359, v: 150.203, visible: true}
  - {color: red, u: 347.353, v: 168.835, visible: true}
- scene: crowded-3
  kind: crowded
  colours: [red, green, blue]
  camera_height_m: 0.37199
  cubes:
  - {color: green, u: 375.587, v: 146.934, visible: true}
  - {color: red, u: 271.025, v: 312.586, visible: true}
  - {color: red, u: 193.398, v: 264.414, visible: true}
  - {color: red, u: 157.463, v: 213.613, visible: true}
  - {color: green, u: 492.685, v: 205.996, visible: true}
  - {color: red, u: 402.265, v: 247.106, visible: true}
  - {color: green, u: 318.431, v: 177.505, visible: true}
  - {color: green, u: 194.815, v: 149.292, visible: true}
  - {color: blue, u: 262.559, v: 225.283, visible: true}
  - {color: blue, u: 401.978, v: 307.879, visible: true}
  - {color: blue, u: 451.172, v: 115.94, visible: true}
  - {color: green, u: 118.984, v: 169.703, visible: true}
  - {color: red, u: 149.253, v: 315.153, visible: true}
  - {color: blue, u: 508.241, v: 310.496, visible: true}
- scene: closer-0
  kind: closer
  colours: [red, green, blue]
  camera_height_m: 0.26362
  cubes:
  - {color: red, u: 306.918, v: 112.076, visible: true}
  - {color: blue, u: 533.356, v: 162.278, visible: true}
  - {color: green, u: 316.965, v: 270.707, visible: true}
  - {color: red, u: 106.281, v: 278.228, visible: true}
  - {color: green, u: 414.589, v: 221.162, visible: true}
  - {color: green, u: 585.157, v: 267.676, visible: true}
  - {color: blue, u: 158.242, v: 92.309, visible: true}
  - {color: red, u: 434.125, v: 123.738, visible: true}
- scene: closer-1
  kind: closer
  colours: [red, green, blue]
  camera_height_m: 0.26237
  cubes:
  - {color: red, u: 407.133, v: 338.205, visible: true}
  - {color: red, u: 582.114, v: 259.882, visible: true}
  - {color: blue, u: 170.203, v: 222.527, visible: true}
  - {color: red, u: 406.429, v: 180.725, visible: true}
  - {color: green, u: 503.339, v: 298.317, visible: true}
  - {color: green, u: 291.447, v: 62.554, visible: true}
  - {color: blue, u: 291.471, v: 310.812, visible: true}
  - {color: green, u: 306.042, v: 167.779, visible: true}
- scene: closer-2
  kind: closer
  colours: [red, green, blue]
  camera_height_m: 0.25849
  cubes:
  - {color: green, u: 488.436, v: 279.804, visible: true}
  - {color: green, u: 95.219, v: 186.998, visible: true}
  - {color: red, u: 343.978, v: 214.023, visible: true}
  - {color: red, u: 64.703, v: 346.584, visible: true}
  - {color: blue, u: 465.254, v: 133.841, visible: true}
  - {color: red, u: 197.978, v: 292.328, visible: true}
  - {color: green, u: 357.712, v: 101.984, visible: true}
  - {color: blue, u: 356.208, v: 419.301, visible: true}
- scene: closer-3
  kind: closer
  colours: [red, green, blue]
  camera_height_m: 0.26163
  cubes:
  - {color: red, u: 502.269, v: 165.573, visible: true}
  - {color: red, u: 175.022, v: 265.362, visible: true}
  - {color: green, u: 398.03, v: 392.405, visible: true}
  - {color: blue, u: 439.25, v: 109.381, visible: true}
  - {color: green, u: 56.352, v: 171.469, visible: true}
- scene: farther-0
  kind: farther
  colours: [red, green, blue]
  camera_height_m: 0.48964
  cubes:
  - {color: green, u: 375.023, v: 264.909, visible: true}
  - {color: red, u: 305.669, v: 189.084, visible: true}
  - {color: blue, u: 402.033, v: 161.468, visible: true}
  - {color: red, u: 271.022, v: 286.346, visible: true}
  - {color: blue, u: 477.94, v: 235.953, visible: true}
  - {color: green, u: 220.018, v: 276.062, visible: true}
- scene: farther-1
  kind: farther
  colours: [red, green, blue]
  camera_height_m: 0.47064
  cubes:
  - {color: blue, u: 276.464, v: 300.161, visible: true}
  - {color: green, u: 399.03, v: 299.726, visible: true}
  - {color: green, u: 250.264, v: 180.131, visible: true}
  - {color: red, u: 456.79, v: 306.438, visible: true}
  - {color: green, u: 320.565, v: 249.073, visible: true}
  - {color: blue, u: 339.353, v: 205.655, visible: true}
  - {color: red, u: 240.381, v: 271.66, visible: true}
  - {color: red, u: 461.114, v: 217.047, visible: true}
- scene: farther-2
  kind: farther
  colours: [red, green, blue]
  camera_height_m: 0.48322
  cubes:
  - {color: green, u: 235.414, v: 203.639, visible: true}
  - {color: red, u: 442.075, v: 298.129, visible: true}
  - {color: blue, u: 357.876, v: 250.974, visible: true}
  - {color: blue, u: 174.753, v: 240.319, visible: true}
  - {color: red, u: 279.175, v: 223.04, visible: true}
  - {color: green, u: 391.158, v: 168.091, visible: true}
- scene: farther-3
  kind: farther
  colours: [red, green, blue]
  camera_height_m: 0.4759
  cubes:
  - {color: green, u: 323.633, v: 308.304, visible: true}
  - {color: green, u: 466.839, v: 312.77, visible: true}
  - {color: red, u: 405.399, v: 314.316, visible: true}
  - {color: green, u: 274.379, v: 253.106, visible: true}
  - {color: red, u: 210.562, v: 254.534, visible: true}
  - {color: blue, u: 409.217, v: 265.363, visible: true}
  - {color: red, u: 427.187, v: 177.96, visible: true}
  - {color: blue, u: 276.936, v: 172.559, visible: true}
- scene: pastel-warm-0
  kind: pastel-warm
  colours: [red, green, blue]
  camera_height_m: 0.36778
  cubes:
  - {color: red, u: 469.912, v: 196.355, visible: true}
  - {color: red, u: 263.053, v: 168.873, visible: true}
  - {color: blue, u: 485.076, v: 140.114, visible: true}
  - {color: green, u: 397.818, v: 295.194, visible: true}
  - {color: green, u: 194.037, v: 323.083, visible: true}
- scene: pastel-warm-1
  kind: pastel-warm
  colours: [red, green, blue]
  camera_height_m: 0.36443
  cubes:
  - {color: blue, u: 157.402, v: 278.148, visible: true}
  - {color: green, u: 183.352, v: 175.923, visible: true}
  - {color: red, u: 342.12, v: 248.176, visible: true}
  - {color: green, u: 445.224, v: 331.405, visible: true}
  - {color: red, u: 400.125, v: 237.939, visible: true}
- scene: pastel-warm-2
  kind: pastel-warm
  colours: [red, green, blue]
  camera_height_m: 0.35707
  cubes:
  - {color: green, u: 222.903, v: 266.582, visible: true}
  - {color: green, u: 325.175, v: 253.121, visible: true}
  - {color: blue, u: 423.845, v: 263.654, visible: true}
  - {color: red, u: 223.165, v: 183.809, visible: true}
  - {color: red, u: 340.599, v: 119.458, visible: true}
- scene: pastel-warm-3
  kind: pastel-warm
  colours: [red, green, blue]
  camera_height_m: 0.37002
  cubes:
  - {color: blue, u: 507.499, v: 248.672, visible: true}
  - {color: green, u: 510.722, v: 159.192, visible: true}
  - {color: red, u: 124.444, v: 147.119, visible: true}
  - {color: blue, u: 238.702, v: 338.034, visible: true}
  - {color: green, u: 358.645, v: 194.014, visible: true}
  - {color: red, u: 236.739, v: 187.505, visible: true}
- scene: faded-dim-wood-0
  kind: faded-dim-wood
  colours: [red, green, blue]
  camera_height_m: 0.37317
  cubes:
  - {color: red, u: 260.39, v: 212.584, visible: true}
  - {color: green, u: 295.883, v: 283.872, visible: true}
  - {color: red, u: 203.181, v: 364.988, visible: true}
  - {color: blue, u: 365.016, v: 173.516, visible: true}
  - {color: red, u: 229.687, v: 293.59, visible: true}
  - {color: blue, u: 482.222, v: 202.885, visible: true}
  - {color: green, u: 499.402, v: 346.345, visible: true}
- scene: faded-dim-wood-1
  kind: faded-dim-wood
  colours: [red, green, blue]
  camera_height_m: 0.36989
  cubes:
  - {color: blue, u: 333.127, v: 298.328, visible: true}
  - {color: red, u: 317.271, v: 209.993, visible: true}
  - {color: red, u: 138.282, v: 267.132, visible: true}
  - {color: green, u: 193.822, v: 157.326, visible: true}
  - {color: green, u: 405.436, v: 354.489, visible: true}
  - {color: blue, u: 521.885, v: 251.31, visible: true}
  - {color: red, u: 203.162, v: 329.179, visible: true}
- scene: faded-dim-wood-2
  kind: faded-dim-wood
  colours: [red, green, blue]
  camera_height_m: 0.36678
  cubes:
  - {color: green, u: 370.36, v: 221.573, visible: true}
  - {color: blue, u: 268.402, v: 219.622, visible: true}
  - {color: red, u: 392.867, v: 153.165, visible: true}
  - {color: red, u: 259.858, v: 279.023, visible: true}
  - {color: blue, u: 144.181, v: 165.731, visible: true}
  - {color: green, u: 339.624, v: 286.257, visible: true}
  - {color: red, u: 481.027, v: 152.52, visible: true}
- scene: faded-dim-wood-3
  kind: faded-dim-wood
  colours: [red, green, blue]
  camera_height_m: 0.36575
  cubes:
  - {color: green, u: 348.562, v: 146.413, visible: true}
  - {color: green, u: 128.361, v: 204.599, visible: true}
  - {color: red, u: 146.379, v: 346.214, visible: true}
  - {color: blue, u: 417.429, v: 271.8, visible: true}
  - {color: red, u: 324.658, v: 348.286, visible: true}
  - {color: red, u: 226.398, v: 313.04, visible: true}
  - {color: blue, u: 216.997, v: 225.563, visible: true}
- scene: missing-colour-0
  kind: missing-colour
  colours: [red, blue]
  camera_height_m: 0.36208
  cubes:
  - {color: red, u: 516.713, v: 353.371, visible: true}
  - {color: blue, u: 314.028, v: 172.952, visible: true}
  - {color: red, u: 299.099, v: 339.918, visible: true}
  - {color: blue, u: 349.813, v: 254.235, visible: true}
  - {color: red, u: 215.4, v: 327.126, visible: true}
  - {color: red, u: 448.459, v: 325.718, visible: true}
  - {color: blue, u: 145.104, v: 266.136, visible: true}
- scene: missing-colour-1
  kind: missing-colour
  colours: [red, blue]
  camera_height_m: 0.36872
  cubes:
  - {color: red, u: 384.117, v: 210.919, visible: true}
  - {color: red, u: 156.302, v: 304.328, visible: true}
  - {color: red, u: 187.759, v: 177.65, visible: true}
  - {color: blue, u: 361.706, v: 309.474, visible: true}
  - {color: blue, u: 329.307, v: 260.803, visible: true}
- scene: missing-colour-2
  kind: missing-colour
  colours: [red, blue]
  camera_height_m: 0.37285
  cubes:
  - {color: red, u: 292.619, v: 217.78, visible: true}
  - {color: blue, u: 376.787, v: 173.167, visible: true}
  - {color: blue, u: 235.23, v: 262.681, visible: true}
  - {color: blue, u: 411.465, v: 295.886, visible: true}
  - {color: red, u: 338.818, v: 291.735, visible: true}
  - {color: red, u: 179.679, v: 310.015, visible: true}
- scene: missing-colour-3
  kind: missing-colour
  colours: [red, blue]
  camera_height_m: 0.36075
  cubes:
  - {color: red, u: 530.194, v: 220.145, visible: true}
  - {color: red, u: 396.414, v: 218.264, visible: true}
  - {color: red, u: 290.655, v: 237.775, visible: true}
  - {color: blue, u: 134.944, v: 281.038, visible: true}
  - {color: blue, u: 305.0, v: 129.138, visible: true}
  - {color: blue, u: 325.317, v: 334.311, visible: true}
