# objects: the axis sets world.object, labels must differ, mesh files must exist
base: ../../../configs/default.yaml
variants:
  - label: a
    set: {world.object: soup_can}
objects:
  - mesh:/no/such/folder/model.obj
  - mesh:/another/folder/model.obj
  - {label: x}
seeds: [1]
# expect: {dir}/objects.yaml:5: variants[1].set: world.object is the objects axis; a variant may not set it (remove `objects:` or this override)
# expect: {dir}/objects.yaml:7: objects[1]: mesh file '/no/such/folder/model.obj' not found (relative paths are from the working folder, as for aom run)
# expect: {dir}/objects.yaml:8: objects[2]: label 'folder' is already used by the object at line 7; give one of them {label: ..., object: ...}
# expect: {dir}/objects.yaml:9: objects[3].object: missing: the value for world.object (or `recording: FOLDER` to replay a recording)
