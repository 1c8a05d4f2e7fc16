# time limit, repeat, metrics, baseline and bootstrap with wrong values
base: ../../../configs/default.yaml
variants: [{label: asift}, {label: orb, set: [features.plugin=orb, just_a_word]}]
seeds: [1]
repeat: 0
time_limit: 10 minutes
metrics: [fscore_3mm, fscore_3mm, [nested]]
baseline: orbb
bootstrap: {samples: 5, seeds: 3}
# expect: {dir}/bad_values.yaml:3: variants[2].set: expected KEY=VALUE (as for aom run --set); got 'just_a_word'
# expect: {dir}/bad_values.yaml:5: repeat: expected an integer >= 1; got '0'
# expect: {dir}/bad_values.yaml:6: time_limit: expected a positive duration: seconds, or with s, m or h (90, 15m, 2h); got '10 minutes'
# expect: {dir}/bad_values.yaml:7: metrics: 'fscore_3mm' is listed twice
# expect: {dir}/bad_values.yaml:7: metrics: expected a metrics.json key (e.g. fscore_3mm); got a list
# expect: {dir}/bad_values.yaml:8: baseline: 'orbb' is not a variant's label; did you mean 'orb'? (variants: asift, orb)
# expect: {dir}/bad_values.yaml:9: bootstrap.seeds: unknown key; did you mean 'seed'? (allowed: samples, seed)
# expect: {dir}/bad_values.yaml:9: bootstrap.samples: expected an integer >= 100; got '5'
