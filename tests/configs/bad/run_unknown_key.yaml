# run accepts name and root
run:
  nmae: trial
# expect: {dir}/run_unknown_key.yaml:3: run.nmae: unknown key; did you mean 'name'? (run accepts: name, root)
