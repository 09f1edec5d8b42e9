#include "scanfeat/io/json.h"

#include <nlohmann/json.hpp>

namespace scanfeat {
namespace io {

using nlohmann::json;

namespace {

template <int R, int C>
json matrix(const Eigen::Matrix<double, R, C>& m) {
  json a = json::array();
  for (int i = 0; i < R; ++i) {
    json row = json::array();
    for (int j = 0; j < C; ++j) row.push_back(m(i, j));
    a.push_back(std::move(row));
  }
  return a;
}

template <int R, int C>
bool readMatrix(const json& a, Eigen::Matrix<double, R, C>& m) {
  if (!a.is_array() || a.size() != R) return false;
  for (int i = 0; i < R; ++i) {
    if (!a[i].is_array() || a[i].size() != C) return false;
    for (int j = 0; j < C; ++j) {
      if (!a[i][j].is_number()) return false;
      m(i, j) = a[i][j].get<double>();
    }
  }
  return true;
}

void putLandmarks(json& j, const Landmarks& lm) {
  json lines = json::array(), circles = json::array(), ellipses = json::array(), corners = json::array(),
       edges = json::array();
  for (const auto& l : lm.lines)
    lines.push_back({{"theta", l.theta}, {"d", l.d}, {"cov", matrix(l.cov)},
                     {"p0", {l.p0.x(), l.p0.y()}}, {"p1", {l.p1.x(), l.p1.y()}},
                     {"first", l.first}, {"last", l.last}});
  for (const auto& c : lm.circles)
    circles.push_back({{"xc", c.xc}, {"yc", c.yc}, {"rho", c.rho}, {"cov", matrix(c.cov)},
                       {"first", c.first}, {"last", c.last}});
  for (const auto& e : lm.ellipses)
    ellipses.push_back({{"xc", e.xc}, {"yc", e.yc}, {"a", e.a}, {"b", e.b}, {"phi", e.phi}, {"cov", matrix(e.cov)},
                        {"first", e.first}, {"last", e.last}});
  for (const auto& c : lm.corners)
    corners.push_back({{"type", c.type == CornerType::real ? "real" : "virtual"}, {"x", c.x}, {"y", c.y},
                       {"alpha", c.alpha}, {"cov", matrix(c.cov)}});
  for (const auto& e : lm.edges)
    edges.push_back({{"x", e.x}, {"y", e.y}, {"alpha", e.alpha}, {"cov", matrix(e.cov)}, {"index", e.index}});
  j["lines"] = std::move(lines);
  j["circles"] = std::move(circles);
  j["ellipses"] = std::move(ellipses);
  j["corners"] = std::move(corners);
  j["edges"] = std::move(edges);
}

Status getLandmarks(const json& j, Landmarks& lm) {
  lm.clear();
  auto err = [](const std::string& what) { return Status::error(StatusCode::io_error, "bad or missing " + what); };
  try {
    for (const auto& o : j.value("lines", json::array())) {
      LineSegment l;
      l.theta = o.at("theta").get<double>();
      l.d = o.at("d").get<double>();
      if (!readMatrix(o.at("cov"), l.cov)) return err("line cov");
      l.p0 << o.at("p0").at(0).get<double>(), o.at("p0").at(1).get<double>();
      l.p1 << o.at("p1").at(0).get<double>(), o.at("p1").at(1).get<double>();
      l.first = o.value("first", 0);
      l.last = o.value("last", 0);
      lm.lines.push_back(l);
    }
    for (const auto& o : j.value("circles", json::array())) {
      CircleSegment c;
      c.xc = o.at("xc").get<double>();
      c.yc = o.at("yc").get<double>();
      c.rho = o.at("rho").get<double>();
      if (!readMatrix(o.at("cov"), c.cov)) return err("circle cov");
      c.first = o.value("first", 0);
      c.last = o.value("last", 0);
      lm.circles.push_back(c);
    }
    for (const auto& o : j.value("ellipses", json::array())) {
      EllipseSegment e;
      e.xc = o.at("xc").get<double>();
      e.yc = o.at("yc").get<double>();
      e.a = o.at("a").get<double>();
      e.b = o.at("b").get<double>();
      e.phi = o.at("phi").get<double>();
      if (!readMatrix(o.at("cov"), e.cov)) return err("ellipse cov");
      e.first = o.value("first", 0);
      e.last = o.value("last", 0);
      lm.ellipses.push_back(e);
    }
    for (const auto& o : j.value("corners", json::array())) {
      Corner c;
      c.type = o.at("type").get<std::string>() == "real" ? CornerType::real : CornerType::virtual_corner;
      c.x = o.at("x").get<double>();
      c.y = o.at("y").get<double>();
      c.alpha = o.at("alpha").get<double>();
      if (!readMatrix(o.at("cov"), c.cov)) return err("corner cov");
      lm.corners.push_back(c);
    }
    for (const auto& o : j.value("edges", json::array())) {
      Edge e;
      e.x = o.at("x").get<double>();
      e.y = o.at("y").get<double>();
      e.alpha = o.at("alpha").get<double>();
      if (!readMatrix(o.at("cov"), e.cov)) return err("edge cov");
      e.index = o.value("index", 0);
      lm.edges.push_back(e);
    }
  } catch (const json::exception& e) {
    return Status::error(StatusCode::io_error, std::string("malformed landmark record: ") + e.what());
  }
  return Status::success();
}

}  // namespace

std::string toJsonLine(const ScanRecord& rec, const Landmarks& lm) {
  json j;
  j["source"] = rec.source;
  j["scan"] = rec.scan;
  j["stamp"] = rec.stamp ? json(*rec.stamp) : json(nullptr);
  j["beams"] = rec.beams;
  j["time_us"] = rec.time_us;
  if (rec.pose) j["pose"] = {(*rec.pose)[0], (*rec.pose)[1], (*rec.pose)[2]};
  putLandmarks(j, lm);
  return j.dump();
}

std::string landmarksToJson(const Landmarks& lm) {
  json j = json::object();
  putLandmarks(j, lm);
  return j.dump();
}

Status fromJsonLine(const std::string& line, ScanRecord& rec, Landmarks& lm) {
  json j = json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Status::error(StatusCode::io_error, "not a JSON object");
  try {
    rec.source = j.value("source", std::string());
    rec.scan = j.value("scan", 0);
    rec.beams = j.value("beams", 0);
    rec.time_us = j.value("time_us", 0.0);
    if (j.contains("stamp") && j["stamp"].is_number()) rec.stamp = j["stamp"].get<double>();
    else rec.stamp.reset();
  } catch (const json::exception& e) {
    return Status::error(StatusCode::io_error, std::string("malformed record header: ") + e.what());
  }
  return getLandmarks(j, lm);
}

Status landmarksFromJson(const std::string& text, Landmarks& lm) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Status::error(StatusCode::io_error, "not a JSON object");
  return getLandmarks(j, lm);
}

}  // namespace io
}  // namespace scanfeat
