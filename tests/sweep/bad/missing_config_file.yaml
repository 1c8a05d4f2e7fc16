# config paths are relative to the sweep file
base: ../../configs/default.yaml
variants:
  - label: a
  - label: b
    config: no_such_config.yaml
seeds: [1]
# expect: {dir}/missing_config_file.yaml:2: base: cannot read config 'tests/configs/default.yaml': no such file (paths are relative to the sweep file)
# expect: {dir}/missing_config_file.yaml:6: variants[2].config: cannot read config '{dir}/no_such_config.yaml': no such file (paths are relative to the sweep file)
