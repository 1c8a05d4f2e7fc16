# The manual arm answered from a file of "ok" lines; its pictures show the fixture camera's box.
arm: {plugin: manual, camera: camera, answers: tests/hardware/data/conformance_answers.txt}
camera: {plugin: fixture_camera, world: scene}
scene: {plugin: fixture_world, box_extents: [0.128, 0.257, 0.119]}
