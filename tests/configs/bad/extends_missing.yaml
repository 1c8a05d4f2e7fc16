# extends a file that is not there
extends: no_such_base.yaml
# expect: {dir}/extends_missing.yaml:2: extends: cannot read '{dir}/no_such_base.yaml': no such file
