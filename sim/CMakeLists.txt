declutter_module(declutter_sim sim declutter_control declutter_perception mujoco::mujoco PkgConfig::OSMESA tinyxml2::tinyxml2)
