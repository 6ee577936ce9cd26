#include "mocca/robot/mass_scaling.hpp"

#include <cmath>
#include <memory>

#include "mocca/common/error.hpp"

namespace mocca::robot {

namespace {

void checkFactor(double s, const std::string& file, const std::string& field) {
  if (!(std::isfinite(s) && s > 0.0)) {
    throw InputError(file, field, "a mass factor must be finite and > 0, got " + std::to_string(s));
  }
}

void scaleBody(mjModel* m, int b, double s) {
  m->body_mass[b] *= s;
  for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] *= s;
}

}  // namespace

void scaleMasses(mjModel* m, double scale, const std::vector<BodyMassScale>& bodies,
                 const std::string& file, const std::string& field) {
  checkFactor(scale, file, field);
  for (const auto& b : bodies) {
    checkFactor(b.scale, file, field + "." + b.body);
    const int id = mj_name2id(m, mjOBJ_BODY, b.body.c_str());
    if (id <= 0) {
      std::string names;
      for (int i = 1; i < m->nbody; ++i) {
        names += (names.empty() ? "" : ", ") + std::string(mj_id2name(m, mjOBJ_BODY, i));
      }
      throw InputError(file, field + "." + b.body,
                       "'" + b.body + "' is not a body of the robot (its bodies: " + names + ")");
    }
  }
  for (int i = 1; i < m->nbody; ++i) scaleBody(m, i, scale);
  for (const auto& b : bodies) scaleBody(m, mj_name2id(m, mjOBJ_BODY, b.body.c_str()), b.scale);
  const std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  mj_setConst(m, d.get());
}

}  // namespace mocca::robot
