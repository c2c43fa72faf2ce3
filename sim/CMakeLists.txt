declutter_module(declutter_sim sim declutter_perception declutter_control mujoco::mujoco PkgConfig::OSMESA tinyxml2::tinyxml2)
