# ${ without a closing brace
arm:
  plugin: fixture_arm
  outcomes: ${HOME
# expect: {dir}/env_unclosed.yaml:4: arm.outcomes: unclosed '${' in '${HOME'; write ${NAME} or $${ for a literal
