#include "mocca/centroidal/momentum_dynamics.hpp"

namespace mocca::centroidal {

MomentumRate momentumRate(double mass, const MomentumState& x,
                          std::span<const WorldWrench> wrenches, const Eigen::Vector3d& gravity_W) {
  MomentumRate d;
  d.r_dot = x.l / mass;
  d.l_dot = mass * gravity_W;
  for (const WorldWrench& w : wrenches) addWrench(x, w, &d);
  return d;
}

void addWrench(const MomentumState& x, const WorldWrench& w, MomentumRate* rate) {
  rate->l_dot += w.f_W;
  rate->kappa_dot += w.tau_W + (w.p_W - x.r).cross(w.f_W);
}

}  // namespace mocca::centroidal
