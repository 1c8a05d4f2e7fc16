# run names are folder names
run:
  name: a/b
# expect: {dir}/run_name_bad.yaml:3: run.name: must be a folder name of letters, digits, '.', '_' or '-'; got 'a/b'
