# What the README's demonstration tune may move (fuzzynav tune ... --tune benchmarks/tune/spec.yaml).
sampler: cmaes
seed: 0
params:
  inputs.front.terms.near[2]: [0.2, 0.7]     # where "near" stops being fully near [m]
  inputs.front.terms.near[3]: [0.5, 1.2]
  inputs.front.terms.medium: [0.3, 2.5]
  inputs.front.terms.far[0]: [0.6, 2.0]
  inputs.front.terms.far[1]: [1.0, 3.0]
  outputs.speed.terms.slow: [0.05, 0.3]
  outputs.speed.terms.cruise: [0.2, 0.5]
  inputs.goal_bearing.terms.ahead: [-40, 40]
  rules[7].weight: [0.3, 1.0]
  rules[8].weight: [0.3, 1.0]
