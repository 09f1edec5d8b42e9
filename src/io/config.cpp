// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/io/config.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace scanfeat {
namespace io {

namespace {

// One entry per configuration key: how to read it into the struct and how to print it.
struct Key {
  std::function<void(const YAML::Node&, LandmarkParams&)> set;
  std::function<std::string(const LandmarkParams&)> get;
};

template <typename T, typename Ref>
Key plain(Ref ref) {
  return {[ref](const YAML::Node& n, LandmarkParams& p) { ref(p) = n.as<T>(); },
          [ref](const LandmarkParams& p) {
            std::ostringstream os;
            os << std::boolalpha << ref(const_cast<LandmarkParams&>(p));
            return os.str();
          }};
}

template <typename Ref>
Key degrees(Ref ref) {
  return {[ref](const YAML::Node& n, LandmarkParams& p) { ref(p) = deg2rad(n.as<double>()); },
          [ref](const LandmarkParams& p) {
            std::ostringstream os;
            os << rad2deg(ref(const_cast<LandmarkParams&>(p)));
            return os.str();
          }};
}

// An enumeration written as one of the given names.
template <typename E, typename Ref>
Key choice(Ref ref, std::vector<std::pair<std::string, E>> names) {
  return {[ref, names](const YAML::Node& n, LandmarkParams& p) {
            const std::string v = n.as<std::string>();
            for (const auto& [name, e] : names)
              if (name == v) {
                ref(p) = e;
                return;
              }
            std::string allowed;
            for (const auto& kv : names) allowed += (allowed.empty() ? "" : ", ") + kv.first;
            throw std::invalid_argument("must be one of: " + allowed);
          },
          [ref, names](const LandmarkParams& p) {
            for (const auto& [name, e] : names)
              if (ref(const_cast<LandmarkParams&>(p)) == e) return name;
            return std::string("?");
          }};
}

// A kind of kinds.h, written by its name.
template <typename E, typename Ref>
Key kindChoice(Ref ref) {
  std::vector<std::pair<std::string, E>> names;
  for (E e : allKinds<E>()) names.emplace_back(toString(e), e);
  return choice<E>(ref, std::move(names));
}

// A list of numbers (YAML sequence), printed in flow style.
template <typename Ref>
Key numbers(Ref ref) {
  return {[ref](const YAML::Node& n, LandmarkParams& p) {
            if (!n.IsSequence())
              throw std::invalid_argument("must be a list of numbers, e.g. [0.01, -0.002]");
            ref(p) = n.as<std::vector<double>>();
          },
          [ref](const LandmarkParams& p) {
            std::ostringstream os;
            os << "[";
            const auto& v = ref(const_cast<LandmarkParams&>(p));
            for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
            os << "]";
            return os.str();
          }};
}

// An optional pose [x, y, theta_deg] (YAML sequence; null or absent: none).
template <typename Ref>
Key pose(Ref ref) {
  return {[ref](const YAML::Node& n, LandmarkParams& p) {
            if (n.IsNull()) {
              ref(p).reset();
              return;
            }
            if (!n.IsSequence() || n.size() != 3)
              throw std::invalid_argument("must be [x, y, theta_deg] (m, m, deg) or null");
            const auto v = n.as<std::vector<double>>();
            ref(p) = std::array<double, 3>{v[0], v[1], deg2rad(v[2])};
          },
          [ref](const LandmarkParams& p) -> std::string {
            const auto& v = ref(const_cast<LandmarkParams&>(p));
            if (!v) return "null";
            std::ostringstream os;
            os << "[" << (*v)[0] << ", " << (*v)[1] << ", " << rad2deg((*v)[2]) << "]";
            return os.str();
          }};
}

using Sections = std::map<std::string, std::map<std::string, Key>>;

// A registered segmenter's section (kinds.h): its name, with its parameter struct's fields.
template <typename Params>
void addSegmenterSection(Sections& k, const char* name, Params SegmenterParams::*params) {
  auto& section = k[name];
  for (const ParamField<Params>& f : Params::fields()) {
    auto ref = [params, m = f.member](LandmarkParams& p) -> double& {
      return p.segmenter.*params.*m;
    };
    section[f.key] = f.degrees ? degrees(ref) : plain<double>(ref);
  }
}

Sections segmenterSections(Sections k) {
#define SCANFEAT_SECTION(id, Params) addSegmenterSection(k, #id, &SegmenterParams::id);
  SCANFEAT_SEGMENTERS(SCANFEAT_SECTION)
#undef SCANFEAT_SECTION
  return k;
}

const Sections& keys() {
  using P = LandmarkParams;
  static const Sections k = segmenterSections({
      {"noise",
       {{"sigma_range", plain<double>([](P& p) -> double& { return p.noise.sigma_range; })},
        {"sigma_bearing", plain<double>([](P& p) -> double& { return p.noise.sigma_bearing; })},
        {"mixed_pixel_probability",
         plain<double>([](P& p) -> double& { return p.noise.mixed_pixel_probability; })}}},
      {"cloud",
       {{"sensor_pose",
         pose([](P& p) -> std::optional<std::array<double, 3>>& { return p.cloud.sensor_pose; })},
        {"use_viewpoint", plain<bool>([](P& p) -> bool& { return p.cloud.use_viewpoint; })},
        {"angle_increment_deg", degrees([](P& p) -> double& { return p.cloud.angle_increment; })}}},
      {"preprocess",
       {{"median_window", plain<int>([](P& p) -> int& { return p.preprocess.median_window; })},
        {"range_bias",
         numbers([](P& p) -> std::vector<double>& { return p.preprocess.range_bias; })},
        {"deskew", plain<bool>([](P& p) -> bool& { return p.preprocess.deskew; })},
        {"motion", choice<PreprocessParams::Motion>(
                       [](P& p) -> PreprocessParams::Motion& { return p.preprocess.motion; },
                       {{"auto", PreprocessParams::Motion::automatic},
                        {"velocity", PreprocessParams::Motion::velocity},
                        {"odometry", PreprocessParams::Motion::odometry}})},
        {"beam_time", plain<double>([](P& p) -> double& { return p.preprocess.beam_time; })},
        {"rotation_period",
         plain<double>([](P& p) -> double& { return p.preprocess.rotation_period; })},
        {"reference",
         choice<PreprocessParams::Reference>(
             [](P& p) -> PreprocessParams::Reference& { return p.preprocess.reference; },
             {{"first", PreprocessParams::Reference::first},
              {"middle", PreprocessParams::Reference::middle},
              {"last", PreprocessParams::Reference::last}})}}},
      {"breakpoints",
       {{"lambda_deg", degrees([](P& p) -> double& { return p.segmenter.breakpoints.lambda; })},
        {"min_cluster_points",
         plain<int>([](P& p) -> int& { return p.segmenter.breakpoints.min_cluster_points; })},
        {"max_gap_beams",
         plain<int>([](P& p) -> int& { return p.segmenter.breakpoints.max_gap_beams; })}}},
      {"curvature",
       {{"k_min", plain<int>([](P& p) -> int& { return p.curvature.k_min; })},
        {"k_max", plain<int>([](P& p) -> int& { return p.curvature.k_max; })},
        {"u_k", plain<double>([](P& p) -> double& { return p.curvature.u_k; })},
        {"smoothing_sigma",
         plain<double>([](P& p) -> double& { return p.curvature.smoothing_sigma; })}}},
      {"segmentation",
       {{"classifier", kindChoice<PieceClassifier>(
                           [](P& p) -> PieceClassifier& { return p.segmentation.classifier; })},
        {"corner_threshold",
         plain<double>([](P& p) -> double& { return p.segmentation.corner_threshold; })},
        {"nms_radius", plain<int>([](P& p) -> int& { return p.segmentation.nms_radius; })},
        {"curve_mean_min",
         plain<double>([](P& p) -> double& { return p.segmentation.curve_mean_min; })},
        {"curve_ss_max",
         plain<double>([](P& p) -> double& { return p.segmentation.curve_ss_max; })},
        {"curve_ratio_min",
         plain<double>([](P& p) -> double& { return p.segmentation.curve_ratio_min; })}}},
      {"lines",
       {{"method", kindChoice<LineFitter>([](P& p) -> LineFitter& { return p.lines.method; })},
        {"min_points", plain<int>([](P& p) -> int& { return p.lines.min_points; })},
        {"min_length", plain<double>([](P& p) -> double& { return p.lines.min_length; })},
        {"model_sigma", plain<double>([](P& p) -> double& { return p.lines.model_sigma; })},
        {"significance", plain<double>([](P& p) -> double& { return p.lines.significance; })},
        {"corner_margin", plain<int>([](P& p) -> int& { return p.lines.corner_margin; })},
        {"refine_radius", plain<int>([](P& p) -> int& { return p.lines.refine_radius; })},
        {"max_split_depth", plain<int>([](P& p) -> int& { return p.lines.max_split_depth; })},
        {"max_end_outliers", plain<int>([](P& p) -> int& { return p.lines.max_end_outliers; })},
        {"extend_grazing", plain<bool>([](P& p) -> bool& { return p.lines.extend_grazing; })}}},
      {"circles",
       {{"method",
         kindChoice<CircleFitter>([](P& p) -> CircleFitter& { return p.circles.method; })},
        {"min_points", plain<int>([](P& p) -> int& { return p.circles.min_points; })},
        {"ellipses", plain<bool>([](P& p) -> bool& { return p.circles.ellipses; })},
        {"small_objects", plain<bool>([](P& p) -> bool& { return p.circles.small_objects; })},
        {"skip_grazing_faces",
         plain<bool>([](P& p) -> bool& { return p.circles.skip_grazing_faces; })},
        {"min_facing_cosine",
         plain<double>([](P& p) -> double& { return p.circles.min_facing_cosine; })},
        {"second_order_covariance",
         plain<bool>([](P& p) -> bool& { return p.circles.second_order_covariance; })},
        {"fitted_selection", plain<bool>([](P& p) -> bool& { return p.circles.fitted_selection; })},
        {"ellipse_method", kindChoice<EllipseFitter>(
                               [](P& p) -> EllipseFitter& { return p.circles.ellipse_method; })},
        {"min_radius", plain<double>([](P& p) -> double& { return p.circles.min_radius; })},
        {"max_radius", plain<double>([](P& p) -> double& { return p.circles.max_radius; })},
        {"max_iterations", plain<int>([](P& p) -> int& { return p.circles.fit.max_iterations; })},
        {"residual", choice<CircleFitOptions::Residual>(
                         [](P& p) -> CircleFitOptions::Residual& { return p.circles.fit.residual; },
                         {{"range", CircleFitOptions::Residual::range},
                          {"geometric", CircleFitOptions::Residual::geometric},
                          {"algebraic", CircleFitOptions::Residual::algebraic}})},
        {"covariance",
         choice<CircleFitOptions::Covariance>(
             [](P& p) -> CircleFitOptions::Covariance& { return p.circles.fit.covariance; },
             {{"propagated", CircleFitOptions::Covariance::propagated},
              {"three_point", CircleFitOptions::Covariance::three_point}})},
        {"initial_guess",
         choice<CircleFitOptions::Initial>(
             [](P& p) -> CircleFitOptions::Initial& { return p.circles.fit.initial; },
             {{"three_point", CircleFitOptions::Initial::three_point},
              {"algebraic", CircleFitOptions::Initial::algebraic}})}}},
      {"corners",
       {{"min_angle_deg", degrees([](P& p) -> double& { return p.corners.min_angle; })},
        {"max_angle_deg", degrees([](P& p) -> double& { return p.corners.max_angle; })},
        {"real_max_distance",
         plain<double>([](P& p) -> double& { return p.corners.real_max_distance; })},
        {"virtual_corners", plain<bool>([](P& p) -> bool& { return p.corners.virtual_corners; })},
        {"virtual_max_distance",
         plain<double>([](P& p) -> double& { return p.corners.virtual_max_distance; })},
        {"virtual_max_sigma",
         plain<double>([](P& p) -> double& { return p.corners.virtual_max_sigma; })},
        {"dedup_distance",
         plain<double>([](P& p) -> double& { return p.corners.dedup_distance; })}}},
      {"edges",
       {{"enabled", plain<bool>([](P& p) -> bool& { return p.edges.enabled; })},
        {"same_line_distance",
         plain<double>([](P& p) -> double& { return p.edges.same_line_distance; })},
        {"skip_mixed_end", plain<bool>([](P& p) -> bool& { return p.edges.skip_mixed_end; })},
        {"skip_grazing_faces",
         plain<bool>([](P& p) -> bool& { return p.edges.skip_grazing_faces; })}}},
  });
  return k;
}

}  // namespace

Status parseParamsYaml(const std::string& text, LandmarkParams& params) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::error(StatusCode::invalid_parameter,
                         std::string("YAML syntax error: ") + e.what());
  }
  if (root.IsNull()) return Status::success();
  if (!root.IsMap())
    return Status::error(StatusCode::invalid_parameter, "the configuration must be a YAML mapping");
  LandmarkParams p = params;
  // Keys that are not plain names (YAML allows maps and lists as keys) throw on conversion.
  try {
    for (const auto& sec : root) {
      const std::string name = sec.first.as<std::string>();
      if (name == "segmenter") {  // the one top-level scalar: which segmenter runs first
        const std::string v = sec.second.IsScalar() ? sec.second.as<std::string>() : "";
        if (!fromString(v, p.segmenter.kind)) {
          return Status::error(
              StatusCode::invalid_parameter,
              "configuration key 'segmenter' must be one of: " + kindNames<SegmenterKind>());
        }
        continue;
      }
      auto it = keys().find(name);
      if (it == keys().end())
        return Status::error(StatusCode::invalid_parameter,
                             "unknown configuration section '" + name + "'");
      if (!sec.second.IsMap())
        return Status::error(StatusCode::invalid_parameter,
                             "section '" + name + "' must be a mapping");
      for (const auto& kv : sec.second) {
        const std::string key = kv.first.as<std::string>();
        auto k = it->second.find(key);
        if (k == it->second.end())
          return Status::error(StatusCode::invalid_parameter,
                               "unknown configuration key '" + name + "." + key + "'");
        try {
          k->second.set(kv.second, p);
        } catch (const YAML::Exception&) {
          return Status::error(
              StatusCode::invalid_parameter,
              "configuration key '" + name + "." + key + "' has a value of the wrong type");
        } catch (const std::invalid_argument& e) {
          return Status::error(StatusCode::invalid_parameter,
                               "configuration key '" + name + "." + key + "' " + e.what());
        }
      }
    }
  } catch (const YAML::Exception& e) {
    return Status::error(StatusCode::invalid_parameter,
                         std::string("malformed configuration: ") + e.what());
  }
  Status s = p.validate();
  if (!s.ok()) return s;
  params = p;
  return Status::success();
}

Status loadParamsYaml(const std::string& path, LandmarkParams& params) {
  // A configuration is a small regular file: a directory, a device or an endless pipe is not.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return Status::error(StatusCode::io_error,
                         std::filesystem::exists(path, ec)
                             ? "the configuration must be a regular file"
                             : "cannot open configuration file (no such file)");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxConfigBytes)
    return Status::error(StatusCode::io_error, "configuration file larger than " +
                                                   std::to_string(kMaxConfigBytes >> 10) + " KB");
  std::ifstream f(path);
  if (!f) return Status::error(StatusCode::io_error, "cannot open configuration file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parseParamsYaml(ss.str(), params);
}

std::string paramsToYaml(const LandmarkParams& params) {
  std::ostringstream os;
  os << "segmenter: " << toString(params.segmenter.kind) << "\n";
  for (const auto& [sec, ks] : keys()) {
    os << sec << ":\n";
    for (const auto& [name, key] : ks) os << "  " << name << ": " << key.get(params) << "\n";
  }
  return os.str();
}

}  // namespace io
}  // namespace scanfeat
