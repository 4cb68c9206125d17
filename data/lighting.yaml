# Lighting presets for the TinyRenderer: direction the light comes from (base frame, towards the light),
# light colour (RGB), and ambient / diffuse / specular coefficients.
version: 1
presets:
  neutral: {direction: [0.15, 0.10, 1.0], color: [1.0, 1.0, 1.0], ambient: 0.45, diffuse: 0.55, specular: 0.05}
  warm:    {direction: [-0.25, 0.20, 1.0], color: [1.0, 0.86, 0.66], ambient: 0.45, diffuse: 0.55, specular: 0.05}
  cold:    {direction: [0.20, -0.30, 1.0], color: [0.80, 0.90, 1.0], ambient: 0.40, diffuse: 0.60, specular: 0.05}
  dim:     {direction: [0.10, 0.25, 1.0], color: [0.85, 0.85, 0.85], ambient: 0.25, diffuse: 0.35, specular: 0.02}
