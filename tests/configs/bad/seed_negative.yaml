# seeds are integers >= 0
seed: -3
# expect: {dir}/seed_negative.yaml:2: seed: must be >= 0; got -3
