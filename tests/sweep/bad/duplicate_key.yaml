# a key written twice: the first is kept, the rest of the file is still checked
base: ../../../configs/default.yaml
variants: [{label: a}]
seeds: [1]
seeds: [2]
repeat: x
# expect: {dir}/duplicate_key.yaml:5: seeds: duplicate key (first set at line 4); keep one
# expect: {dir}/duplicate_key.yaml:6: repeat: expected an integer >= 1; got 'x'
