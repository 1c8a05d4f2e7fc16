extends: "ase.yaml
see

#--ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿbase--
se¼ed: 3
Ör map_voxel: 0.012
camera:
  plugin: sim_camera
  wp¥th: 320

#--set--
pipeline.max_looxelø 0.006
camera:
 0max_looxel: 0.006
el: 0.006
camera7:
 0max_looxel: 0.006
camera:in: feed=7camera:in: feed=7
