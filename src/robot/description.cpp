#include "mocca/robot/description.hpp"

#include <cmath>

#include "mocca/common/error.hpp"
#include "mocca/common/yaml.hpp"

namespace mocca::robot {

namespace {

FrameRef readFrame(const YamlNode& node) {
  const bool site = node.has("site");
  const bool body = node.has("body");
  if (site == body) node.fail("give exactly one of 'site' or 'body'");
  FrameRef ref;
  ref.kind = site ? FrameRef::Kind::kSite : FrameRef::Kind::kBody;
  ref.name = node.required(site ? "site" : "body").asString();
  return ref;
}

double readFriction(const YamlNode& node) {
  const auto mu = node.optional("friction");
  if (!mu) return 0.8;
  return mu->asPositive();
}

}  // namespace

RobotDescription loadRobotDescription(const std::filesystem::path& yaml_file) {
  const auto root = YamlNode::loadFile(yaml_file);
  root.allowOnly({"name", "model", "simulation_model", "base", "feet", "point_contacts",
                  "nominal_posture", "limits", "planning"});
  RobotDescription desc;
  desc.file = std::filesystem::absolute(yaml_file).lexically_normal();
  desc.name = root.required("name").asString();

  const auto model = root.required("model");
  std::filesystem::path model_path = model.asString();
  if (model_path.is_relative()) model_path = desc.file.parent_path() / model_path;
  desc.model_file = model_path.lexically_normal();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(desc.model_file, ec)) {
    model.fail("model file not found: " + desc.model_file.string());
  }
  desc.simulation_model_file = desc.model_file;
  if (const auto sim = root.optional("simulation_model")) {
    std::filesystem::path p = sim->asString();
    if (p.is_relative()) p = desc.file.parent_path() / p;
    desc.simulation_model_file = p.lexically_normal();
    if (!std::filesystem::is_regular_file(desc.simulation_model_file, ec)) {
      sim->fail("model file not found: " + desc.simulation_model_file.string());
    }
  }
  desc.base_body = root.required("base").asString();

  const auto feet = root.required("feet");
  for (const auto& f : feet.elements()) {
    f.allowOnly({"name", "site", "body", "offset", "half_extents", "friction"});
    FootDescription foot;
    foot.name = f.required("name").asString();
    foot.frame = readFrame(f);
    if (const auto off = f.optional("offset")) foot.offset = off->asVector(3);
    const auto he = f.required("half_extents");
    foot.half_extents = he.asVector(2);
    if (!(foot.half_extents.minCoeff() > 0.0) || !foot.half_extents.allFinite()) {
      he.fail("sole half-extents must be positive, got [" + std::to_string(foot.half_extents[0]) +
              ", " + std::to_string(foot.half_extents[1]) + "]");
    }
    foot.friction = readFriction(f);
    for (const auto& other : desc.feet) {
      if (other.name == foot.name)
        f.required("name").fail("duplicate foot name '" + foot.name + "'");
    }
    desc.feet.push_back(foot);
  }
  if (desc.feet.empty()) feet.fail("at least one foot is required");

  if (const auto pcs = root.optional("point_contacts")) {
    for (const auto& p : pcs->elements()) {
      p.allowOnly({"name", "site", "body", "offset", "friction"});
      PointContactDescription pc;
      pc.name = p.required("name").asString();
      pc.frame = readFrame(p);
      if (const auto off = p.optional("offset")) pc.offset = off->asVector(3);
      pc.friction = readFriction(p);
      desc.point_contacts.push_back(pc);
    }
  }

  if (const auto posture = root.optional("nominal_posture")) {
    posture->allowOnly({"keyframe", "joints"});
    if (const auto key = posture->optional("keyframe")) desc.nominal_keyframe = key->asString();
    if (const auto joints = posture->optional("joints")) {
      for (const auto& name : joints->keys()) {
        desc.nominal_joints[name] = joints->required(name).asDouble();
      }
    }
  }

  if (const auto limits = root.optional("limits")) {
    limits->allowOnly({"torque", "position", "velocity"});
    if (const auto t = limits->optional("torque")) {
      for (const auto& name : t->keys()) desc.torque_limits[name] = t->required(name).asPositive();
    }
    if (const auto p = limits->optional("position")) {
      for (const auto& name : p->keys()) {
        const auto node = p->required(name);
        const Eigen::Vector2d range = node.asVector(2);
        if (!(range[0] < range[1])) node.fail("lower limit must be below upper limit");
        desc.position_limits[name] = range;
      }
    }
    if (const auto v = limits->optional("velocity")) {
      for (const auto& name : v->keys())
        desc.velocity_limits[name] = v->required(name).asPositive();
    }
  }

  if (const auto planning = root.optional("planning")) {
    planning->allowOnly({"max_contact_distance_m", "nominal_com_height_m"});
    if (const auto d = planning->optional("max_contact_distance_m")) {
      desc.max_contact_distance = d->asPositive();
    }
    if (const auto h = planning->optional("nominal_com_height_m")) {
      desc.nominal_com_height = h->asPositive();
    }
  }
  return desc;
}

}  // namespace mocca::robot
