# time limit, repeat, metrics, baseline and bootstrap with wrong values
base: base.yaml
variants: [{label: asift}, {label: orb, set: [features.plugin=orb, just_a_word]}]
seeds: [1]
repeat: 0
time_limit: 10 minutes
metrics: [fscore_3mm, fscore_3mm, [nested]]
baseline: orbb
bootstrap: {samples: 5, seeds: 3}
