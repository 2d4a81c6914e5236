name: duplicate
inputs:
  x: {range: [0, 1], terms: {lo: {triangle: [0, 0, 1]}}}
  x: {range: [0, 2], terms: {lo: {triangle: [0, 0, 2]}}}
outputs:
  y: {range: [0, 1], default: 0, terms: {lo: {triangle: [0, 0, 1]}}}
rules:
  - if x is lo then y is lo
