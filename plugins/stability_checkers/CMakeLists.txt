# Stability checkers: can the object stand on side S2 of a support change
# (obb_center, the method's; support_polygon)?
aom_add_plugin(aom_stability_checkers SOURCES stance_rules.cpp obb_center.cpp support_polygon.cpp
  LINK_LIBRARIES aom::box_frame)
