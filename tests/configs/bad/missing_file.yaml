# a path that must exist
arm:
  plugin: fixture_arm
  outcomes: no_such_outcomes.txt
# expect: {dir}/missing_file.yaml:4: arm.outcomes: 'no_such_outcomes.txt' does not exist (looked for {absdir}/no_such_outcomes.txt); relative paths resolve against the config file's folder
