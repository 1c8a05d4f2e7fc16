# ${ without a closing brace
arm:
  plugin: fixture_arm
  outcomes: ${HOME
