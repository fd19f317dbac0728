// zmp_eval: ground wrench, ZMP and all ZMP derivatives of a robot standing on one link, for joint states from a CSV.
//
//   zmp_eval (--urdf FILE | --model nao-v5 | --model nao-v6) --root LINK --states IN.csv [--out OUT.csv]
//            [--independent-mimics]
//
// IN.csv: a header row, then one state a row, with columns q_<joint>, dq_<joint>, ddq_<joint> [rad, rad/s, rad/s²]
// for every movable joint (every joint that is a coordinate: with coupled mimics, a mimic joint's columns may be
// given and must then agree with the coupling; they are not copied). Other columns are copied through unchanged.
// OUT.csv (stdout by default): the copied columns; fx,fy,fz,tx,ty,tz (the wrench the ground exerts on the robot, N
// and N m about the sole origin, root-link frame); zmp_x,zmp_y [m]; status; then per joint, in the order of the q_
// columns, dzmpx_dtheta_<j>, dzmpy_dtheta_<j>, dzmpx_dthetad_<j>, dzmpy_dthetad_<j>, dzmpx_dthetadd_<j>,
// dzmpy_dthetadd_<j>. Numbers have 17 significant digits; a row without ground contact has status
// no_ground_contact and nan for the ZMP and its derivatives. Bad files, options or rows: a message on stderr, exit 2,
// no output.
#include <CLI/CLI.hpp>

#include "kickdyn/dynamics/zmp.hpp"
#include "kickdyn/dynamics/zmp_derivatives.hpp"
#include "kickdyn/model/model.hpp"
#include "kickdyn/robots/nao.hpp"
#ifdef KICKDYN_ZMP_EVAL_HAS_URDF
#include "kickdyn/urdf/urdf.hpp"
#endif

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr int kRefused = 2;

/// Splits one CSV line into raw fields (double-quoted fields may contain commas; quotes are kept verbatim).
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    }
    if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::string trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r");
  if (begin == std::string::npos) {
    return "";
  }
  return text.substr(begin, text.find_last_not_of(" \t\r") - begin + 1);
}

bool parseNumber(const std::string& text, double& value) {
  const std::string field = trim(text);
  if (field.empty()) {
    return false;
  }
  char* end = nullptr;
  errno = 0;
  value = std::strtod(field.c_str(), &end);
  return errno == 0 && end == field.c_str() + field.size() && std::isfinite(value);
}

std::string number(double value) {
  if (std::isnan(value)) {
    return "nan";
  }
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

/// Where a joint's three inputs are in a row, and how it enters the model.
struct JointColumns {
  std::string joint;
  std::size_t q = 0, dq = 0, ddq = 0;
  bool has_q = false, has_dq = false, has_ddq = false;
  std::ptrdiff_t coordinate = -1;  // −1: a coupled mimic joint (checked, not a coordinate)
};

kickdyn::RobotDescription loadDescription(const std::string& urdf, const std::string& model_name) {
  if (!urdf.empty()) {
#ifdef KICKDYN_ZMP_EVAL_HAS_URDF
    return kickdyn::urdf::parseFile(urdf);
#else
    throw std::invalid_argument("--urdf needs kickdyn's optional URDF component (urdfdom was not found when "
                                "zmp_eval was built); use --model nao-v5 or --model nao-v6");
#endif
  }
  return kickdyn::nao::description(model_name == "nao-v6" ? kickdyn::nao::Version::V6 : kickdyn::nao::Version::V5);
}

int run(const std::string& urdf, const std::string& model_name, const std::string& root, const std::string& states,
        const std::string& out_path, bool independent_mimics) {
  const kickdyn::RobotDescription description = loadDescription(urdf, model_name);
  const kickdyn::Model<double> model(description, root,
                                     independent_mimics ? kickdyn::MimicHandling::Independent
                                                        : kickdyn::MimicHandling::Coupled);

  std::ifstream in(states);
  if (!in) {
    throw std::invalid_argument("cannot open states file '" + states + "'");
  }
  std::string line;
  if (!std::getline(in, line) || trim(line).empty()) {
    throw std::invalid_argument("states file '" + states + "' has no header row");
  }
  const std::vector<std::string> header = splitCsv(line);

  // Classify the header: joint inputs (q_/dq_/ddq_ of a revolute joint) or copied columns.
  std::map<std::string, const kickdyn::JointDescription*> revolute;
  for (const auto& joint : description.joints) {
    if (joint.type == kickdyn::JointType::Revolute) {
      revolute[joint.name] = &joint;
    }
  }
  std::vector<JointColumns> joints;  // in the order of their first column
  std::map<std::string, std::size_t> joint_slot;
  std::vector<std::size_t> copied;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string name = trim(header[c]);
    std::string joint;
    int kind = -1;
    for (const auto& [prefix, k] : {std::pair<std::string, int>{"ddq_", 2}, {"dq_", 1}, {"q_", 0}}) {
      if (name.rfind(prefix, 0) == 0) {
        joint = name.substr(prefix.size());
        kind = k;
        break;
      }
    }
    if (kind < 0 || !revolute.count(joint)) {
      if (kind >= 0 && description.findJoint(joint) == nullptr) {
        throw std::invalid_argument("column '" + name + "' of '" + states + "' names no joint of robot '" +
                                    description.name + "'");
      }
      if (kind >= 0) {
        throw std::invalid_argument("column '" + name + "' of '" + states + "' names the fixed joint '" + joint + "'");
      }
      copied.push_back(c);
      continue;
    }
    if (!joint_slot.count(joint)) {
      joint_slot[joint] = joints.size();
      JointColumns columns;
      columns.joint = joint;
      if (const auto index = model.coordinateIndex(joint)) {
        columns.coordinate = static_cast<std::ptrdiff_t>(*index);
      }
      joints.push_back(columns);
    }
    JointColumns& columns = joints[joint_slot[joint]];
    bool& has = kind == 0 ? columns.has_q : (kind == 1 ? columns.has_dq : columns.has_ddq);
    if (has) {
      throw std::invalid_argument("column '" + name + "' appears twice in '" + states + "'");
    }
    has = true;
    (kind == 0 ? columns.q : (kind == 1 ? columns.dq : columns.ddq)) = c;
  }
  for (Eigen::Index i = 0; i < model.numCoordinates(); ++i) {
    const std::string& joint = model.coordinateName(i);
    const auto slot = joint_slot.find(joint);
    if (slot == joint_slot.end() || !joints[slot->second].has_q || !joints[slot->second].has_dq ||
        !joints[slot->second].has_ddq) {
      throw std::invalid_argument("states file '" + states + "' lacks one of the columns q_" + joint + ", dq_" +
                                  joint + ", ddq_" + joint);
    }
  }
  for (const auto& columns : joints) {
    if (!columns.has_q || !columns.has_dq || !columns.has_ddq) {
      throw std::invalid_argument("states file '" + states + "' has only some of q_/dq_/ddq_" + columns.joint);
    }
  }

  // Read and check every row before computing anything.
  struct Row {
    std::vector<std::string> fields;
    Eigen::VectorXd q, qd, qdd;
  };
  std::vector<Row> rows;
  std::vector<std::string> errors;
  const Eigen::Index n = model.numCoordinates();
  for (std::size_t line_number = 2; std::getline(in, line); ++line_number) {
    if (trim(line).empty()) {
      continue;
    }
    const std::string where = "'" + states + "' line " + std::to_string(line_number);
    Row row{splitCsv(line), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
    if (row.fields.size() != header.size()) {
      errors.push_back(where + ": " + std::to_string(row.fields.size()) + " fields, the header has " +
                       std::to_string(header.size()));
      continue;
    }
    bool ok = true;
    std::vector<std::array<double, 3>> values(joints.size());
    for (std::size_t j = 0; j < joints.size() && ok; ++j) {
      const std::size_t columns[3] = {joints[j].q, joints[j].dq, joints[j].ddq};
      for (int k = 0; k < 3 && ok; ++k) {
        if (!parseNumber(row.fields[columns[k]], values[j][static_cast<std::size_t>(k)])) {
          errors.push_back(where + ": column '" + trim(header[columns[k]]) + "' is not a finite number: '" +
                           trim(row.fields[columns[k]]) + "'");
          ok = false;
        }
      }
      if (ok && joints[j].coordinate >= 0) {
        const auto i = static_cast<Eigen::Index>(joints[j].coordinate);
        row.q(i) = values[j][0];
        row.qd(i) = values[j][1];
        row.qdd(i) = values[j][2];
      }
    }
    // With coupled mimics, the mimic joint's inputs (if given) must follow the joint it mimics.
    for (std::size_t j = 0; j < joints.size() && ok; ++j) {
      if (joints[j].coordinate >= 0) {
        continue;
      }
      const auto& mimic = *description.findJoint(joints[j].joint)->mimic;
      const auto leader = *model.coordinateIndex(mimic.joint);
      const double expected[3] = {mimic.multiplier * row.q(leader) + mimic.offset, mimic.multiplier * row.qd(leader),
                                  mimic.multiplier * row.qdd(leader)};
      for (int k = 0; k < 3; ++k) {
        const double given = values[j][static_cast<std::size_t>(k)];
        if (std::abs(given - expected[k]) > 1e-6 * (1.0 + std::abs(expected[k]))) {
          errors.push_back(where + ": " + joints[j].joint + " mimics " + mimic.joint + " but its " +
                           (k == 0 ? "q_" : (k == 1 ? "dq_" : "ddq_")) + " value " + number(given) + " is not " +
                           number(expected[k]) + " (use --independent-mimics to treat it as its own joint)");
          ok = false;
          break;
        }
      }
    }
    if (ok) {
      rows.push_back(std::move(row));
    }
  }
  if (!errors.empty()) {
    for (std::size_t e = 0; e < errors.size() && e < 20; ++e) {
      std::cerr << "zmp_eval: " << errors[e] << "\n";
    }
    if (errors.size() > 20) {
      std::cerr << "zmp_eval: ... and " << errors.size() - 20 << " more bad rows\n";
    }
    return kRefused;
  }

  std::ofstream file;
  if (!out_path.empty()) {
    file.open(out_path);
    if (!file) {
      throw std::invalid_argument("cannot write output file '" + out_path + "'");
    }
  }
  std::ostream& out = out_path.empty() ? std::cout : file;
  std::vector<const JointColumns*> outputs;  // joints with derivative columns, in input order
  for (const auto& columns : joints) {
    if (columns.coordinate >= 0) {
      outputs.push_back(&columns);
    }
  }
  for (std::size_t c : copied) {
    out << header[c] << ",";
  }
  out << "fx,fy,fz,tx,ty,tz,zmp_x,zmp_y,status";
  for (const auto* columns : outputs) {
    const std::string& j = columns->joint;
    out << ",dzmpx_dtheta_" << j << ",dzmpy_dtheta_" << j << ",dzmpx_dthetad_" << j << ",dzmpy_dthetad_" << j
        << ",dzmpx_dthetadd_" << j << ",dzmpy_dthetadd_" << j;
  }
  out << "\n";

  kickdyn::Workspace<double> workspace(model);
  kickdyn::ZmpDerivatives<double> result(model);
  const kickdyn::ZmpSettings<double> settings;
  for (const Row& row : rows) {
    const kickdyn::Status status =
        kickdyn::computeZmpDerivatives(model, workspace, row.q, row.qd, row.qdd, settings, result);
    for (std::size_t c : copied) {
      out << row.fields[c] << ",";
    }
    const auto& f = result.wrench.force;
    const auto& t = result.wrench.moment;
    out << number(f(0)) << "," << number(f(1)) << "," << number(f(2)) << "," << number(t(0)) << "," << number(t(1))
        << "," << number(t(2)) << "," << number(result.zmp(0)) << "," << number(result.zmp(1)) << ","
        << kickdyn::statusName(status);
    for (const auto* columns : outputs) {
      const auto i = static_cast<Eigen::Index>(columns->coordinate);
      out << "," << number(result.dzmp_dq(0, i)) << "," << number(result.dzmp_dq(1, i)) << ","
          << number(result.dzmp_dqd(0, i)) << "," << number(result.dzmp_dqd(1, i)) << ","
          << number(result.dzmp_dqdd(0, i)) << "," << number(result.dzmp_dqdd(1, i));
    }
    out << "\n";
  }
  out.flush();
  if (!out) {
    throw std::invalid_argument("writing the output failed");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Ground wrench, ZMP and ZMP derivatives of a robot standing on one link (kickdyn)"};
  std::string urdf, model_name, root, states, out_path;
  bool independent_mimics = false;
  auto* urdf_option = app.add_option("--urdf", urdf, "robot description as a URDF file");
  auto* model_option = app.add_option("--model", model_name, "built-in robot model")
                           ->check(CLI::IsMember({"nao-v5", "nao-v6"}));
  urdf_option->excludes(model_option);
  model_option->excludes(urdf_option);
  app.add_option("--root", root, "support link the tree is rooted at, e.g. l_sole")->required();
  app.add_option("--states", states, "input CSV: q_<joint>, dq_<joint>, ddq_<joint> columns")->required();
  app.add_option("--out", out_path, "output CSV (default: stdout)");
  app.add_flag("--independent-mimics", independent_mimics, "treat every mimic joint as its own coordinate");
  try {
    app.parse(argc, argv);
    if (urdf.empty() && model_name.empty()) {
      throw CLI::RequiredError("--urdf or --model");
    }
  } catch (const CLI::ParseError& error) {
    const int code = app.exit(error);
    return code == 0 ? 0 : kRefused;
  }
  try {
    return run(urdf, model_name, root, states, out_path, independent_mimics);
  } catch (const std::exception& error) {
    std::cerr << "zmp_eval: " << error.what() << "\n";
    return kRefused;
  }
}
