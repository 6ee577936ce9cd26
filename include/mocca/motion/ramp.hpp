#pragma once
// Small smooth building blocks of the motion layer: the quintic smoothstep (a C² ramp from 0 to 1
// with zero first and second derivatives at both ends; mocca/common/smoothstep.hpp) and SO(3)'s
// exp and log (mocca/common/so3.hpp). Header only, allocation-free, no exceptions.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "mocca/common/smoothstep.hpp"
#include "mocca/common/so3.hpp"

namespace mocca::motion {

/// The quintic smoothstep and its value-and-derivatives type live in mocca/common/smoothstep.hpp
/// (the one home of the smoothsteps).
using mocca::Scalar3;
using mocca::smoothRamp;

/// SO(3)'s log and exp live in mocca/common/so3.hpp (their one home, shared with the controller's
/// pose errors and the metrics).
using mocca::expSO3;
using mocca::logSO3;

}  // namespace mocca::motion
