# replay_camera, replay_arm, replay_world: a recording of `aom run --record`
# (TUM RGB-D layout, sdk/support/recording) played back through the device slots.
aom_add_plugin(aom_replay SOURCES replay.cpp LINK_LIBRARIES aom::recording)
