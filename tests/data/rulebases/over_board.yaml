# Loads, but does not fit one default chip: a rule of 5 inputs (4 ports), 3 outputs (2 ports).
name: over-board
engine: {mode: board}
inputs:
  a: {range: [0, 1], terms: {lo: {triangle: [0, 0, 1]}}}
  b: {range: [0, 1], terms: {lo: {triangle: [0, 0, 1]}}}
  c: {range: [0, 1], terms: {lo: {triangle: [0, 0, 1]}}}
  d: {range: [0, 1], terms: {lo: {triangle: [0, 0, 1]}}}
  e: {range: [0, 1], terms: {lo: {triangle: [0, 0, 1]}}}
outputs:
  u: {range: [0, 1], default: 0, terms: {lo: {triangle: [0, 0, 1]}}}
  v: {range: [0, 1], default: 0, terms: {lo: {triangle: [0, 0, 1]}}}
  w: {range: [0, 1], default: 0, terms: {lo: {triangle: [0, 0, 1]}}}
rules:
  - if a is lo and b is lo and c is lo and d is lo and e is lo then u is lo
  - if a is lo then u is lo and v is lo and w is lo
