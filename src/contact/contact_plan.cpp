#include "mocca/contact/contact_plan.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "mocca/common/error.hpp"

namespace mocca::contact {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw InputError(file, field, message);
  }

  void checkKeys(const YAML::Node& node, const std::string& field,
                 const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(field, "expected a mapping");
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.contains(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(field.empty() ? key : field + "." + key, "unknown key (allowed: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(field, "expected a number");
    try {
      const double v = node.as<double>();
      if (!std::isfinite(v)) fail(field, "expected a finite number, got " + node.Scalar());
      return v;
    } catch (const YAML::Exception&) {
      fail(field, "expected a number, got '" + node.Scalar() + "'");
    }
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(field, "expected a string");
    return node.Scalar();
  }

  bool boolean(const YAML::Node& node, const std::string& field) const {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(field, "expected true or false, got '" + (node.IsScalar() ? node.Scalar() : "?") + "'");
    }
  }

  Eigen::VectorXd vector(const YAML::Node& node, const std::string& field, int size) const {
    if (!node.IsSequence() || static_cast<int>(node.size()) != size) {
      fail(field, "expected a list of " + std::to_string(size) + " numbers");
    }
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v(i) = number(node[i], field + "[" + std::to_string(i) + "]");
    return v;
  }

  ContactType type(const YAML::Node& node, const std::string& field) const {
    const std::string t = text(node, field);
    if (t == "surface") return ContactType::kSurface;
    if (t == "point") return ContactType::kPoint;
    fail(field, "expected 'surface' or 'point', got '" + t + "'");
  }
};

std::string effectorField(std::size_t e) { return "effectors[" + std::to_string(e) + "]"; }

}  // namespace

int ContactPlan::numContacts() const {
  int n = 0;
  for (const auto& e : effectors) n += static_cast<int>(e.contacts.size());
  return n;
}

Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void validate(const ContactPlan& plan) {
  const std::string file = plan.file.string();
  if (!(plan.duration > 0.0) || !std::isfinite(plan.duration)) {
    throw InputError(file, "duration_s",
                     "must be a positive number of seconds, got " + fmt(plan.duration));
  }
  if (plan.effectors.empty()) throw InputError(file, "effectors", "at least one is required");
  std::set<std::string> names;
  for (std::size_t e = 0; e < plan.effectors.size(); ++e) {
    const EndEffector& eff = plan.effectors[e];
    const std::string ef = effectorField(e) + " (" + eff.name + ")";
    if (eff.name.empty()) throw InputError(file, effectorField(e) + ".name", "must not be empty");
    if (!names.insert(eff.name).second) {
      throw InputError(file, effectorField(e) + ".name",
                       "duplicate effector name '" + eff.name + "'");
    }
    for (std::size_t c = 0; c < eff.contacts.size(); ++c) {
      const Contact& ct = eff.contacts[c];
      const std::string cf = ef + ".contacts[" + std::to_string(c) + "]";
      if (!(ct.t_start >= 0.0)) {
        throw InputError(file, cf + ".start_s", "must be >= 0, got " + fmt(ct.t_start));
      }
      if (!(ct.t_end > ct.t_start)) {
        throw InputError(file, cf + ".end_s",
                         "must be after start_s = " + fmt(ct.t_start) + ", got " + fmt(ct.t_end));
      }
      if (ct.t_end > plan.duration + 1e-12) {
        throw InputError(
            file, cf + ".end_s",
            fmt(ct.t_end) + " is after the horizon duration_s = " + fmt(plan.duration));
      }
      if (c > 0 && ct.t_start < eff.contacts[c - 1].t_end) {
        throw InputError(file, cf + ".start_s",
                         fmt(ct.t_start) + " overlaps the previous contact of '" + eff.name +
                             "', which ends at " + fmt(eff.contacts[c - 1].t_end));
      }
      const ContactSurface& s = ct.surface;
      if (!(s.friction > 0.0) || !std::isfinite(s.friction)) {
        throw InputError(file, cf + ".friction", "must be > 0, got " + fmt(s.friction));
      }
      if (s.type == ContactType::kSurface &&
          !(s.half_extents.x() > 0.0 && s.half_extents.y() > 0.0)) {
        throw InputError(file, cf + ".half_extents_m",
                         "a surface contact needs positive half-extents, got [" +
                             fmt(s.half_extents.x()) + ", " + fmt(s.half_extents.y()) + "]");
      }
      if (!s.p_WC.allFinite()) throw InputError(file, cf + ".position_m", "must be finite");
      const Eigen::Matrix3d err = s.R_WC.transpose() * s.R_WC - Eigen::Matrix3d::Identity();
      if (!s.R_WC.allFinite() || err.norm() > 1e-6 || s.R_WC.determinant() < 0.0) {
        throw InputError(file, cf, "the orientation is not a proper rotation");
      }
    }
  }
  if (plan.mass && !(*plan.mass > 0.0)) {
    throw InputError(file, "mass_kg", "must be > 0, got " + fmt(*plan.mass));
  }
  if (plan.max_contact_distance && !(*plan.max_contact_distance > 0.0)) {
    throw InputError(file, "max_contact_distance_m",
                     "must be > 0, got " + fmt(*plan.max_contact_distance));
  }
  if (plan.nominal_com_height && !(*plan.nominal_com_height > 0.0)) {
    throw InputError(file, "nominal_com_height_m",
                     "must be > 0, got " + fmt(*plan.nominal_com_height));
  }
}

ContactPlan parseContactPlan(const std::string& yaml_text, const std::string& name,
                             const std::filesystem::path& base_dir) {
  Reader rd{name};
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    rd.fail("", std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap()) rd.fail("", "expected a mapping at the top level");
  rd.checkKeys(root, "",
               {"robot", "mass_kg", "max_contact_distance_m", "nominal_com_height_m", "duration_s",
                "initial_com_m", "planner", "effectors"});
  ContactPlan plan;
  plan.file = name;
  if (root["robot"]) {
    std::filesystem::path p = rd.text(root["robot"], "robot");
    if (p.is_relative() && !base_dir.empty()) p = base_dir / p;
    plan.robot = p.lexically_normal();
  }
  if (root["mass_kg"]) plan.mass = rd.number(root["mass_kg"], "mass_kg");
  if (root["max_contact_distance_m"]) {
    plan.max_contact_distance = rd.number(root["max_contact_distance_m"], "max_contact_distance_m");
  }
  if (root["nominal_com_height_m"]) {
    plan.nominal_com_height = rd.number(root["nominal_com_height_m"], "nominal_com_height_m");
  }
  if (root["initial_com_m"]) {
    plan.initial_com = rd.vector(root["initial_com_m"], "initial_com_m", 3);
  }
  if (root["planner"]) {
    if (!root["planner"].IsMap()) rd.fail("planner", "expected a mapping");
    plan.planner = std::make_shared<const YAML::Node>(root["planner"]);
  }
  const YAML::Node effs = root["effectors"];
  if (!effs) rd.fail("effectors", "missing (a list of end-effectors)");
  if (!effs.IsSequence()) rd.fail("effectors", "expected a list");
  double last_end = 0.0;
  for (std::size_t e = 0; e < effs.size(); ++e) {
    const YAML::Node en = effs[e];
    const std::string ef = effectorField(e);
    rd.checkKeys(en, ef, {"name", "type", "half_extents_m", "friction", "contacts"});
    EndEffector eff;
    if (!en["name"]) rd.fail(ef + ".name", "missing");
    eff.name = rd.text(en["name"], ef + ".name");
    const std::string efn = ef + " (" + eff.name + ")";
    eff.type = en["type"] ? rd.type(en["type"], efn + ".type") : ContactType::kSurface;
    std::optional<Eigen::Vector2d> half;
    if (en["half_extents_m"]) half = rd.vector(en["half_extents_m"], efn + ".half_extents_m", 2);
    double friction = 0.7;
    if (en["friction"]) friction = rd.number(en["friction"], efn + ".friction");
    const YAML::Node cs = en["contacts"];
    if (!cs) rd.fail(efn + ".contacts", "missing (a list of contacts)");
    if (!cs.IsSequence()) rd.fail(efn + ".contacts", "expected a list");
    for (std::size_t c = 0; c < cs.size(); ++c) {
      const YAML::Node cn = cs[c];
      const std::string cf = efn + ".contacts[" + std::to_string(c) + "]";
      rd.checkKeys(cn, cf,
                   {"start_s", "end_s", "position_m", "quaternion_wxyz", "rpy_rad", "type",
                    "half_extents_m", "friction"});
      Contact ct;
      if (!cn["start_s"]) rd.fail(cf + ".start_s", "missing");
      if (!cn["end_s"]) rd.fail(cf + ".end_s", "missing");
      if (!cn["position_m"]) rd.fail(cf + ".position_m", "missing");
      ct.t_start = rd.number(cn["start_s"], cf + ".start_s");
      ct.t_end = rd.number(cn["end_s"], cf + ".end_s");
      ct.surface.p_WC = rd.vector(cn["position_m"], cf + ".position_m", 3);
      if (cn["quaternion_wxyz"] && cn["rpy_rad"]) {
        rd.fail(cf, "give either quaternion_wxyz or rpy_rad, not both");
      }
      if (cn["quaternion_wxyz"]) {
        const Eigen::VectorXd q = rd.vector(cn["quaternion_wxyz"], cf + ".quaternion_wxyz", 4);
        if (std::abs(q.norm() - 1.0) > 1e-3) {
          rd.fail(cf + ".quaternion_wxyz",
                  "must be a unit quaternion (w, x, y, z), norm is " + fmt(q.norm()));
        }
        ct.surface.R_WC =
            Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
      } else if (cn["rpy_rad"]) {
        const Eigen::VectorXd a = rd.vector(cn["rpy_rad"], cf + ".rpy_rad", 3);
        ct.surface.R_WC = rotationFromRpy(a(0), a(1), a(2));
      }
      ct.surface.type = cn["type"] ? rd.type(cn["type"], cf + ".type") : eff.type;
      if (cn["half_extents_m"]) {
        ct.surface.half_extents = rd.vector(cn["half_extents_m"], cf + ".half_extents_m", 2);
      } else if (half) {
        ct.surface.half_extents = *half;
      } else if (ct.surface.type == ContactType::kSurface) {
        rd.fail(cf + ".half_extents_m", "missing (give it on the contact or on the effector)");
      }
      ct.surface.friction = cn["friction"] ? rd.number(cn["friction"], cf + ".friction") : friction;
      last_end = std::max(last_end, ct.t_end);
      eff.contacts.push_back(ct);
    }
    plan.effectors.push_back(std::move(eff));
  }
  plan.duration = root["duration_s"] ? rd.number(root["duration_s"], "duration_s") : last_end;
  validate(plan);
  return plan;
}

ContactPlan loadContactPlan(const std::filesystem::path& yaml_file) {
  std::ifstream in(yaml_file);
  if (!in) throw InputError(yaml_file.string(), "", "cannot open the file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::filesystem::path abs = std::filesystem::absolute(yaml_file);
  return parseContactPlan(buf.str(), yaml_file.string(), abs.parent_path());
}

}  // namespace mocca::contact
