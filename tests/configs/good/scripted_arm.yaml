# A path parameter that must exist, relative to this file.
arm: {plugin: fixture_arm, outcomes: outcomes.txt}
