#include "perception/depth_frame.h"

// DepthFrame is plain data; its conversions (cloud, PNG, PCD) live in perception/cloud.cc.
