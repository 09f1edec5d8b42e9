// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/io/json.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "scanfeat/landmarks/line_quality.h"

namespace scanfeat {
namespace io {

using nlohmann::json;

std::string toValidUtf8(const std::string& t) {
  std::string out;
  out.reserve(t.size());
  const auto* s = reinterpret_cast<const unsigned char*>(t.data());
  const std::size_t n = t.size();
  auto cont = [&](std::size_t k) { return k < n && (s[k] & 0xC0) == 0x80; };
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    std::size_t len = 0;  // length of a valid sequence at i, 0 if none
    if (c < 0x80) {
      len = 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = cont(i + 1) ? 2 : 0;
    } else if (c >= 0xE0 && c <= 0xEF) {
      const unsigned char lo = c == 0xE0 ? 0xA0 : 0x80, hi = c == 0xED ? 0x9F : 0xBF;
      len = i + 1 < n && s[i + 1] >= lo && s[i + 1] <= hi && cont(i + 2) ? 3 : 0;
    } else if (c >= 0xF0 && c <= 0xF4) {
      const unsigned char lo = c == 0xF0 ? 0x90 : 0x80, hi = c == 0xF4 ? 0x8F : 0xBF;
      len = i + 1 < n && s[i + 1] >= lo && s[i + 1] <= hi && cont(i + 2) && cont(i + 3) ? 4 : 0;
    }
    if (len) {
      out.append(t, i, len);
      i += len;
    } else {  // the byte as U+0080..U+00FF
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
      ++i;
    }
  }
  return out;
}

namespace {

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

// JSON text is written directly (keys in alphabetical order, as a std::map-backed JSON
// library would print them): serialising through a DOM cost more than the extraction.
class Writer {
 public:
  explicit Writer(std::string& out) : out_(out) {}
  void literal(const char* s) {  // a value written as it is
    sep();
    out_ += s;
  }
  void key(const char* k) {
    sep();
    out_ += '"';
    out_ += k;
    out_ += "\":";
    first_ = true;  // the value that follows needs no comma
  }
  void number(double v) {
    sep();
    if (!std::isfinite(v)) {
      out_ += "null";
      return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, r.ptr);
    // Keep integral doubles recognisable as floating point ("2.0", not "2").
    if (std::find_if(buf, r.ptr, [](char c) { return c == '.' || c == 'e'; }) == r.ptr)
      out_ += ".0";
  }
  void integer(long v) {
    sep();
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, r.ptr);
  }
  void string(const std::string& raw) {
    sep();
    out_ += '"';
    const bool ascii = std::all_of(raw.begin(), raw.end(), [](char c) { return (c & 0x80) == 0; });
    const std::string fixed = ascii ? std::string() : toValidUtf8(raw);
    const std::string& v = ascii ? raw : fixed;
    for (const char c : v) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        out_ += '\\';
        out_ += c;
      } else if (u < 0x20) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\u%04x", u);
        out_ += buf;
      } else {
        out_ += c;
      }
    }
    out_ += '"';
  }
  void null() {
    sep();
    out_ += "null";
  }
  void open(char c) {
    sep();
    out_ += c;
    first_ = true;
  }
  void close(char c) {
    out_ += c;
    first_ = false;
  }
  template <int R, int C>
  void matrix(const Eigen::Matrix<double, R, C>& m) {
    open('[');
    for (int i = 0; i < R; ++i) {
      open('[');
      for (int j = 0; j < C; ++j) number(m(i, j));
      close(']');
    }
    close(']');
  }
  void point(double x, double y) {
    open('[');
    number(x);
    number(y);
    close(']');
  }

 private:
  void sep() {
    if (!first_) out_ += ',';
    first_ = false;
  }
  std::string& out_;
  bool first_ = true;
};

// The mean of the finite intensities of beams first..last (round the end of a full-circle scan
// when first > last); NaN for none.
double meanIntensity(const std::vector<float>& v, int first, int last) {
  const int n = static_cast<int>(v.size());
  if (first < 0 || last < 0 || first >= n || last >= n) return std::nan("");
  double sum = 0;
  int k = 0;
  for (int b = first;; b = (b + 1) % n) {
    if (std::isfinite(v[b])) sum += v[b], ++k;
    if (b == last) break;
  }
  return k ? sum / k : std::nan("");
}

// The five landmark arrays as members of the object being written (keys sorted). With the
// scan's intensities, lines, circles, ellipses and edges get their readings' mean intensity.
void putLandmarks(Writer& w, const Landmarks& lm, const std::vector<float>* intensities = nullptr,
                  bool line_quality = false) {
  auto intensity = [&](int first, int last) {
    if (!intensities || intensities->empty()) return;
    const double v = meanIntensity(*intensities, first, last);
    if (std::isfinite(v)) w.key("intensity"), w.number(v);
  };
  w.key("circles");
  w.open('[');
  for (const auto& c : lm.circles) {
    w.open('{');
    w.key("cov"), w.matrix(c.cov);
    w.key("first"), w.integer(c.first);
    intensity(c.first, c.last);
    w.key("last"), w.integer(c.last);
    w.key("n"), w.integer(c.n);
    w.key("rho"), w.number(c.rho);
    w.key("rms"), w.number(c.rms);
    w.key("xc"), w.number(c.xc);
    w.key("yc"), w.number(c.yc);
    w.close('}');
  }
  w.close(']');
  w.key("corners");
  w.open('[');
  for (const auto& c : lm.corners) {
    w.open('{');
    w.key("alpha"), w.number(c.alpha);
    w.key("cov"), w.matrix(c.cov);
    w.key("lines");
    w.open('[');
    w.integer(c.line_a);
    w.integer(c.line_b);
    w.close(']');
    w.key("type"), w.literal(c.type == CornerType::real ? "\"real\"" : "\"virtual\"");
    w.key("x"), w.number(c.x);
    w.key("y"), w.number(c.y);
    w.close('}');
  }
  w.close(']');
  w.key("edges");
  w.open('[');
  for (const auto& e : lm.edges) {
    w.open('{');
    w.key("alpha"), w.number(e.alpha);
    w.key("cov"), w.matrix(e.cov);
    w.key("index"), w.integer(e.index);
    intensity(e.index, e.index);
    w.key("line"), w.integer(e.line);
    w.key("x"), w.number(e.x);
    w.key("y"), w.number(e.y);
    w.close('}');
  }
  w.close(']');
  w.key("ellipses");
  w.open('[');
  for (const auto& e : lm.ellipses) {
    w.open('{');
    w.key("a"), w.number(e.a);
    w.key("b"), w.number(e.b);
    w.key("cov"), w.matrix(e.cov);
    w.key("first"), w.integer(e.first);
    intensity(e.first, e.last);
    w.key("last"), w.integer(e.last);
    w.key("phi"), w.number(e.phi);
    w.key("xc"), w.number(e.xc);
    w.key("yc"), w.number(e.yc);
    w.close('}');
  }
  w.close(']');
  w.key("lines");
  w.open('[');
  for (const auto& l : lm.lines) {
    w.open('{');
    w.key("cov"), w.matrix(l.cov);
    w.key("d"), w.number(l.d);
    w.key("first"), w.integer(l.first);
    intensity(l.first, l.last);
    w.key("last"), w.integer(l.last);
    w.key("n"), w.integer(l.n);
    w.key("p0"), w.point(l.p0.x(), l.p0.y());
    w.key("p1"), w.point(l.p1.x(), l.p1.y());
    if (line_quality) {
      // Readings and residual are the line's own n and rms.
      const LineQuality q = lineQuality(l);
      w.key("quality");
      w.open('{');
      w.key("extent"), w.number(q.extent);
      w.key("incidence"), w.number(q.incidence);
      w.key("range"), w.number(q.range);
      w.key("sigma_offset"), w.number(q.sigma_offset);
      w.key("sigma_theta"), w.number(q.sigma_theta);
      w.key("stability"), w.number(q.stability);
      w.close('}');
    }
    w.key("rms"), w.number(l.rms);
    w.key("theta"), w.number(l.theta);
    w.close('}');
  }
  w.close(']');
}

Status getLandmarks(const json& j, Landmarks& lm) {
  lm.clear();
  auto err = [](const std::string& what) {
    return Status::error(StatusCode::io_error, "bad or missing " + what);
  };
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
      l.n = o.value("n", 0);  // schema 2; absent from older records
      l.rms = o.value("rms", 0.0);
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
      c.n = o.value("n", 0);
      c.rms = o.value("rms", 0.0);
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
      c.type =
          o.at("type").get<std::string>() == "real" ? CornerType::real : CornerType::virtual_corner;
      c.x = o.at("x").get<double>();
      c.y = o.at("y").get<double>();
      c.alpha = o.at("alpha").get<double>();
      if (!readMatrix(o.at("cov"), c.cov)) return err("corner cov");
      if (o.contains("lines")) {
        const json& ls = o["lines"];
        if (!ls.is_array() || ls.size() != 2) return err("corner lines");
        c.line_a = ls[0].get<int>();
        c.line_b = ls[1].get<int>();
      }
      lm.corners.push_back(c);
    }
    for (const auto& o : j.value("edges", json::array())) {
      Edge e;
      e.x = o.at("x").get<double>();
      e.y = o.at("y").get<double>();
      e.alpha = o.at("alpha").get<double>();
      if (!readMatrix(o.at("cov"), e.cov)) return err("edge cov");
      e.index = o.value("index", 0);
      e.line = o.value("line", -1);
      lm.edges.push_back(e);
    }
  } catch (const json::exception& e) {
    return Status::error(StatusCode::io_error,
                         std::string("malformed landmark record: ") + e.what());
  }
  return Status::success();
}

}  // namespace

void appendJsonLine(const ScanRecord& rec, const Landmarks& lm, std::string& out) {
  Writer w(out);
  w.open('{');
  w.key("beams"), w.integer(rec.beams);
  putLandmarks(w, lm, rec.intensities, rec.line_quality);
  if (!rec.frame_id.empty()) w.key("frame_id"), w.string(rec.frame_id);
  if (rec.pose) {
    w.key("pose");
    w.open('[');
    for (double v : *rec.pose) w.number(v);
    w.close(']');
  }
  w.key("scan"), w.integer(rec.scan);
  w.key("schema"), w.integer(kJsonSchemaVersion);
  w.key("source"), w.string(rec.source);
  w.key("stamp");
  if (rec.stamp)
    w.number(*rec.stamp);
  else
    w.null();
  if (rec.timing) w.key("time_us"), w.number(rec.time_us);
  w.close('}');
}

std::string toJsonLine(const ScanRecord& rec, const Landmarks& lm) {
  std::string out;
  appendJsonLine(rec, lm, out);
  return out;
}

std::string landmarksToJson(const Landmarks& lm) {
  std::string out;
  Writer w(out);
  w.open('{');
  putLandmarks(w, lm);
  w.close('}');
  return out;
}

Status fromJsonLine(const std::string& line, ScanRecord& rec, Landmarks& lm) {
  json j = json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return Status::error(StatusCode::io_error, "not a JSON object");
  try {
    rec.source = j.value("source", std::string());
    rec.scan = j.value("scan", 0);
    rec.beams = j.value("beams", 0);
    rec.time_us = j.value("time_us", 0.0);
    if (j.contains("stamp") && j["stamp"].is_number())
      rec.stamp = j["stamp"].get<double>();
    else
      rec.stamp.reset();
    rec.pose.reset();
    if (j.contains("pose")) {
      const json& p = j["pose"];
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
          !p[2].is_number())
        return Status::error(StatusCode::io_error, "bad pose (expected [x, y, theta])");
      rec.pose = std::array<double, 3>{p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
    }
  } catch (const json::exception& e) {
    return Status::error(StatusCode::io_error, std::string("malformed record header: ") + e.what());
  }
  return getLandmarks(j, lm);
}

Status landmarksFromJson(const std::string& text, Landmarks& lm) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    return Status::error(StatusCode::io_error, "not a JSON object");
  return getLandmarks(j, lm);
}

}  // namespace io
}  // namespace scanfeat
