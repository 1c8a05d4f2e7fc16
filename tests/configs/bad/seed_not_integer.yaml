# seeds are integers
seed: seven
# expect: {dir}/seed_not_integer.yaml:2: seed: expected an integer, got 'seven'; the seed is an integer >= 0
