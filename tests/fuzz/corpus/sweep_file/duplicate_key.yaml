# a key written twice: the first is kept, the rest of the file is still checked
base: base.yaml
variants: [{label: a}]
seeds: [1]
seeds: [2]
repeat: x
