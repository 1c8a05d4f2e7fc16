# labels name folders: unique, no spaces or slashes
base: ../../../configs/default.yaml
variants:
  - label: orb
  - label: orb
  - label: "with space"
  - set: {features.plugin: orb}
seeds: [1]
# expect: {dir}/labels.yaml:5: variants[2].label: 'orb' is already the label of the variant at line 4
# expect: {dir}/labels.yaml:6: variants[3].label: 'with space' names folders and table rows: use letters, digits, _ . + -
# expect: {dir}/labels.yaml:7: variants[4].label: missing: every variant needs a label
