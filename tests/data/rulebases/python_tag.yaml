# A file that tries to run code while being loaded: it must be refused, and run nothing.
name: !!python/object/apply:os.system ["echo pwned > MARKER"]
inputs:
  x: {range: [0, 1], terms: {lo: {triangle: [0, 0, 1]}}}
outputs:
  y: {range: [0, 1], default: 0, terms: {lo: {triangle: [0, 0, 1]}}}
rules:
  - if x is lo then y is lo
