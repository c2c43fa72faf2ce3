declutter_module(declutter_sim sim declutter_perception mujoco::mujoco PkgConfig::OSMESA tinyxml2::tinyxml2)
