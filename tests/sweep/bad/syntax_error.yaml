# a YAML syntax error
base: ../../../configs/default.yaml
variants: [{label: a}
seeds: [1]
# expect: {dir}/syntax_error.yaml:4: YAML syntax error: end of sequence flow not found
