# Loads, but check warns: an angle across +-180 without relative_to, an unused term.
name: wraparound
engine: {mode: float}
inputs:
  x:
    range: [0, 1]
    terms: {lo: {triangle: [0, 0, 1]}, hi: {triangle: [0, 1, 1]}, unused: {gaussian: {mean: 0.5, sigma: 0.1}}}
outputs:
  direction:
    range: [-180, 180]
    default: 0
    terms:
      back_ccw: {trapezoid: [120, 170, 180, 180]}
      back_cw:  {trapezoid: [-180, -180, -170, -120]}
rules:
  - if x is lo then direction is back_ccw
  - if x is hi then direction is back_cw
