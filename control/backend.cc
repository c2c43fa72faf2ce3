#include "control/backend.h"
// Backend is an interface; see sim/sim_backend.h and control/ros/ros_backend.h for implementations.
