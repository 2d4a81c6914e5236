# yaml-language-server: $schema=../fuzzynav/data/rulebase.schema.json
#
# The classic tipping problem, for newcomers: how much to tip, from the quality of the
# service and of the food, both scored 0 to 10 (as in scikit-fuzzy's tutorial).
#   fuzzynav infer rulebases/tipping.yaml --set service=9.8 --set food=6.5
name: tipping
description: Tip [% of the bill] from the quality of service and food (scores 0..10).
engine: {mode: float, resolution: 101}
inputs:
  service:
    range: [0, 10]
    terms:
      poor: {triangle: [0, 0, 5]}
      average: {triangle: [0, 5, 10]}
      good: {triangle: [5, 10, 10]}
  food:
    range: [0, 10]
    terms:
      rancid: {trapezoid: [0, 0, 1, 3]}
      delicious: {trapezoid: [7, 9, 10, 10]}
outputs:
  tip:
    range: [0, 25]          # [% of the bill]
    default: 15             # when no rule fires: a plain tip
    terms:
      low: {triangle: [0, 5, 10]}
      medium: {triangle: [10, 15, 20]}
      high: {triangle: [20, 25, 25]}
rules:
  - if service is poor or food is rancid then tip is low
  - if service is average then tip is medium
  - if service is good or food is delicious then tip is high
