# seeds are integers >= 0, each once
base: ../../../configs/default.yaml
variants: [{label: a}]
seeds: [1, two, -3, 1]
# expect: {dir}/bad_seeds.yaml:4: seeds[2]: expected an integer >= 0; got 'two'
# expect: {dir}/bad_seeds.yaml:4: seeds[3]: expected an integer >= 0; got '-3'
# expect: {dir}/bad_seeds.yaml:4: seeds[4]: seed 1 is listed twice (use `repeat:` to run a cell again)
