name: bad
engine: {mode: bord}
inputs:
  front:
    range: [4, 0]
    source: {sonar: [1, 24], reduce: mini}
    terms:
      near: {triangle: [0, 2, 1]}
      far:  {trapzoid: [1, 2, 3, 4]}
  and:
    range: [0, 1]
    terms: {x: {gaussian: [0.5, -1]}}
outputs:
  speed:
    range: [0, 0.5]
    default: 0.7
    relative_to: frnt
    terms:
      slow: {triangle: [0, 0.1, 0.2]}
      out: {triangle: [1, 2, 3]}
rules:
  - if front is nera then speed is slow
  - "if frnt is near then speed is fast with 1.5"
  - if speed is slow then front is near
  - if front is near then speed is slow and speed is slow
  - if front near then speed is slow
  - 3
