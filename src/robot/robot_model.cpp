#include "mocca/robot/robot_model.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "mocca/common/check.hpp"
#include "mocca/common/error.hpp"
#include "mocca/robot/model_cache.hpp"

namespace mocca::robot {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

std::vector<std::string> namesOf(const mjModel* m, int type, int count) {
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) {
    const char* n = mj_id2name(m, type, i);
    if (n != nullptr && *n != '\0') out.emplace_back(n);
  }
  return out;
}

Eigen::Matrix3d quatToMatrix(const mjtNum* quat) {
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R;
  mju_quat2Mat(R.data(), quat);
  return R;
}

}  // namespace

std::shared_ptr<mjModel> loadMjModel(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file.string(), "", "model file not found");
  }
  const auto entry = modelCacheFile(file);
  if (auto cached = loadCacheEntry(entry)) return cached;
  char error[1024] = "";
  mjModel* m = mj_loadXML(file.string().c_str(), nullptr, error, sizeof(error));
  if (m == nullptr) {
    std::string msg = error;
    for (char& c : msg) {
      if (c == '\n') c = ' ';
    }
    throw InputError(file.string(), "", "MuJoCo cannot load the model: " + msg);
  }
  storeCacheEntry(entry, m);
  return std::shared_ptr<mjModel>(m, mj_deleteModel);
}

RobotModel RobotModel::fromYaml(const std::filesystem::path& yaml_file) {
  return RobotModel(loadRobotDescription(yaml_file));
}

int RobotModel::requireId(int type, const std::string& name, const std::string& field,
                          const std::vector<std::string>& existing) const {
  const int id = mj_name2id(model_.get(), type, name.c_str());
  if (id < 0) {
    throw InputError(desc_.file.string(), field,
                     "'" + name + "' is not in the model (it has: " + joinNames(existing) + ")");
  }
  return id;
}

int RobotModel::resolveFrame(const FrameRef& ref, const std::string& field, Eigen::Vector3d* p_BF,
                             Eigen::Matrix3d* R_BF) const {
  const mjModel* m = model_.get();
  if (ref.kind == FrameRef::Kind::kSite) {
    const int site = requireId(mjOBJ_SITE, ref.name, field + ".site", siteNames());
    const Eigen::Matrix3d R_BS = quatToMatrix(m->site_quat + 4 * site);
    const Eigen::Vector3d p_BS = Eigen::Map<const Eigen::Vector3d>(m->site_pos + 3 * site);
    *p_BF = p_BS + R_BS * *p_BF;
    *R_BF = R_BS;
    return m->site_bodyid[site];
  }
  const int body = requireId(mjOBJ_BODY, ref.name, field + ".body", bodyNames());
  *R_BF = Eigen::Matrix3d::Identity();
  return body;
}

namespace {

std::shared_ptr<mjModel> loadDescribedModel(const RobotDescription& description) {
  try {
    return loadMjModel(description.model_file);
  } catch (const InputError& e) {
    throw InputError(description.file.string(), "model", e.what());
  }
}

}  // namespace

RobotModel::RobotModel(const RobotDescription& description)
    : RobotModel(description, loadDescribedModel(description)) {}

RobotModel::RobotModel(const RobotDescription& description, std::shared_ptr<mjModel> model)
    : desc_(description), model_(std::move(model)) {
  if (model_ == nullptr) throw InputError(desc_.file.string(), "model", "no model given");
  const mjModel* m = model_.get();
  const std::string file = desc_.file.string();
  total_mass_ = m->body_subtreemass[0];

  // Floating base: a body with a free joint.
  base_body_ = requireId(mjOBJ_BODY, desc_.base_body, "base", bodyNames());
  if (m->body_jntnum[base_body_] < 1 || m->jnt_type[m->body_jntadr[base_body_]] != mjJNT_FREE) {
    throw InputError(
        file, "base",
        "body '" + desc_.base_body + "' has no free joint (a floating base is required)");
  }
  base_dof_ = m->jnt_dofadr[m->body_jntadr[base_body_]];
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_FREE && j != m->body_jntadr[base_body_]) {
      throw InputError(file, "model", "the model has more than one free joint");
    }
    if (m->jnt_type[j] == mjJNT_BALL) {
      throw InputError(file, "model",
                       "ball joints are not supported (joint '" +
                           std::string(mj_id2name(m, mjOBJ_JOINT, j)) + "')");
    }
  }

  // Actuation: motors on hinge or slide joints.
  for (int a = 0; a < m->nu; ++a) {
    const char* aname = mj_id2name(m, mjOBJ_ACTUATOR, a);
    const std::string label = aname != nullptr ? aname : std::to_string(a);
    if (m->actuator_trntype[a] != mjTRN_JOINT) {
      throw InputError(file, "model", "actuator '" + label + "' does not act on a joint");
    }
    if (m->actuator_gaintype[a] != mjGAIN_FIXED || m->actuator_biastype[a] != mjBIAS_NONE ||
        m->actuator_dyntype[a] != mjDYN_NONE) {
      throw InputError(file, "model",
                       "actuator '" + label + "' is not a torque motor (mocca needs <motor>)");
    }
    const int j = m->actuator_trnid[2 * a];
    actuated_dofs_.push_back(m->jnt_dofadr[j]);
    actuated_qpos_.push_back(m->jnt_qposadr[j]);
    actuator_ids_.push_back(a);
    actuated_names_.emplace_back(mj_id2name(m, mjOBJ_JOINT, j));
  }
  const int na = static_cast<int>(actuated_dofs_.size());
  gears_.resize(na);
  tau_max_.resize(na);
  q_min_.resize(na);
  q_max_.resize(na);
  v_max_.setConstant(na, kInf);
  S_.setZero(na, m->nv);
  for (int i = 0; i < na; ++i) {
    const int a = actuator_ids_[i];
    const int j = m->actuator_trnid[2 * a];
    gears_[i] = m->actuator_gear[6 * a] * m->actuator_gainprm[mjNGAIN * a];
    S_(i, actuated_dofs_[i]) = 1.0;
    double limit = kInf;
    if (m->actuator_ctrllimited[a]) {
      const double lo = m->actuator_ctrlrange[2 * a], hi = m->actuator_ctrlrange[2 * a + 1];
      limit = std::min(std::abs(lo), std::abs(hi)) * std::abs(gears_[i]);
    }
    if (m->actuator_forcelimited[a]) {
      const double lo = m->actuator_forcerange[2 * a], hi = m->actuator_forcerange[2 * a + 1];
      limit = std::min(limit, std::min(std::abs(lo), std::abs(hi)));
    }
    tau_max_[i] = limit;
    q_min_[i] = m->jnt_limited[j] ? m->jnt_range[2 * j] : -kInf;
    q_max_[i] = m->jnt_limited[j] ? m->jnt_range[2 * j + 1] : kInf;
  }
  auto actuatedIndex = [&](const std::string& joint, const std::string& field) {
    for (int i = 0; i < na; ++i) {
      if (actuated_names_[i] == joint) return i;
    }
    throw InputError(
        file, field,
        "'" + joint + "' is not an actuated joint (they are: " + joinNames(actuated_names_) + ")");
  };
  for (const auto& [joint, value] : desc_.torque_limits) {
    tau_max_[actuatedIndex(joint, "limits.torque." + joint)] = value;
  }
  for (const auto& [joint, range] : desc_.position_limits) {
    const int i = actuatedIndex(joint, "limits.position." + joint);
    q_min_[i] = range[0];
    q_max_[i] = range[1];
  }
  for (const auto& [joint, value] : desc_.velocity_limits) {
    v_max_[actuatedIndex(joint, "limits.velocity." + joint)] = value;
  }

  // Nominal posture.
  q_nominal_ = Eigen::Map<const Eigen::VectorXd>(m->qpos0, m->nq);
  if (!desc_.nominal_keyframe.empty()) {
    const int key = mj_name2id(m, mjOBJ_KEY, desc_.nominal_keyframe.c_str());
    if (key < 0) {
      throw InputError(file, "nominal_posture.keyframe",
                       "'" + desc_.nominal_keyframe + "' is not a keyframe of the model (it has: " +
                           joinNames(namesOf(m, mjOBJ_KEY, m->nkey)) + ")");
    }
    q_nominal_ = Eigen::Map<const Eigen::VectorXd>(m->key_qpos + key * m->nq, m->nq);
  }
  for (const auto& [joint, value] : desc_.nominal_joints) {
    const int j = requireId(mjOBJ_JOINT, joint, "nominal_posture.joints." + joint, jointNames());
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) {
      throw InputError(file, "nominal_posture.joints." + joint, "not a hinge or slide joint");
    }
    q_nominal_[m->jnt_qposadr[j]] = value;
  }

  // Frames: feet soles, point contacts, the base.
  auto addFrame = [&](Frame f) {
    if (frameIndex(f.name) >= 0) {
      throw InputError(file, "feet", "duplicate frame name '" + f.name + "'");
    }
    frames_.push_back(std::move(f));
    return static_cast<int>(frames_.size()) - 1;
  };
  for (std::size_t i = 0; i < desc_.feet.size(); ++i) {
    const auto& foot = desc_.feet[i];
    Frame f;
    f.name = foot.name;
    f.role = Frame::Role::kFoot;
    f.p_BF = foot.offset;
    f.body = resolveFrame(foot.frame, "feet[" + std::to_string(i) + "]", &f.p_BF, &f.R_BF);
    f.half_extents = foot.half_extents;
    f.friction = foot.friction;
    feet_.push_back(addFrame(f));
  }
  for (std::size_t i = 0; i < desc_.point_contacts.size(); ++i) {
    const auto& pc = desc_.point_contacts[i];
    Frame f;
    f.name = pc.name;
    f.role = Frame::Role::kPointContact;
    f.p_BF = pc.offset;
    f.body = resolveFrame(pc.frame, "point_contacts[" + std::to_string(i) + "]", &f.p_BF, &f.R_BF);
    f.friction = pc.friction;
    point_contacts_.push_back(addFrame(f));
  }
  Frame base;
  base.name = desc_.base_body;
  base.role = Frame::Role::kBase;
  base.body = base_body_;
  base_frame_ = addFrame(base);
}

int RobotModel::frameIndex(const std::string& name) const {
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    if (frames_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<std::string> RobotModel::bodyNames() const {
  return namesOf(model_.get(), mjOBJ_BODY, model_->nbody);
}
std::vector<std::string> RobotModel::jointNames() const {
  return namesOf(model_.get(), mjOBJ_JOINT, model_->njnt);
}
std::vector<std::string> RobotModel::siteNames() const {
  return namesOf(model_.get(), mjOBJ_SITE, model_->nsite);
}

Eigen::VectorXd RobotModel::integrate(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                      double dt) const {
  checkSize("RobotModel::integrate", "q (nq)", q.size(), nq());
  checkSize("RobotModel::integrate", "v (nv)", v.size(), nv());
  Eigen::VectorXd out = q;
  mj_integratePos(model_.get(), out.data(), v.data(), dt);
  return out;
}

Eigen::VectorXd RobotModel::difference(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1,
                                       double dt) const {
  checkSize("RobotModel::difference", "q0 (nq)", q0.size(), nq());
  checkSize("RobotModel::difference", "q1 (nq)", q1.size(), nq());
  Eigen::VectorXd v(nv());
  mj_differentiatePos(model_.get(), v.data(), dt, q0.data(), q1.data());
  return v;
}

}  // namespace mocca::robot
