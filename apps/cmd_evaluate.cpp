// scanfeat evaluate: detections against simulated ground truth (the paper's Table I).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "common.h"
#include "scanfeat/evaluation/evaluator.h"
#include "scanfeat/io/json.h"

namespace fs = std::filesystem;

namespace scanfeat {
namespace app {

namespace {

struct EvaluateOptions {
  std::string dir;
  std::string detections;
  std::string json_out;
  bool misses = false;
  ParamOptions params;
};

int runEvaluate(const EvaluateOptions& o) {
  const fs::path gt_path = fs::path(o.dir) / "ground_truth.jsonl";
  std::ifstream gt(gt_path);
  if (!gt) {
    reportError(gt_path.string(), "cannot open (run 'scanfeat simulate' first)");
    return 2;
  }
  // Detections given as a file, keyed by source file name; otherwise extracted here.
  std::map<std::string, Landmarks> given;
  if (!o.detections.empty()) {
    std::ifstream in(o.detections);
    if (!in) {
      reportError(o.detections, "cannot open");
      return 2;
    }
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      io::ScanRecord rec;
      Landmarks lm;
      Status s = io::fromJsonLine(line, rec, lm);
      if (!s.ok()) {
        reportError(o.detections + ":" + std::to_string(n), s.message);
        return 2;
      }
      given[rec.source] = lm;
    }
  }
  LandmarkParams params;
  Status s = o.params.build(params);
  if (!s.ok()) {
    std::cerr << "scanfeat: " << s.message << "\n";
    return 2;
  }
  PcdExtractor ex;
  ex.setParams(params);
  eval::Evaluation evaluation;
  evaluation.setLogging(o.misses);
  std::string line;
  int lineno = 0, failures = 0;
  while (std::getline(gt, line)) {
    ++lineno;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    sim::GroundTruth truth;
    if (j.is_discarded() || !j.contains("file") || !j.contains("visible") ||
        !io::landmarksFromJson(j["visible"].dump(), truth.visible).ok() ||
        !io::landmarksFromJson(j.value("acceptable", nlohmann::json::object()).dump(), truth.acceptable).ok()) {
      reportError(gt_path.string() + ":" + std::to_string(lineno), "malformed ground-truth record");
      return 2;
    }
    if (j.contains("marginal_edges") && j["marginal_edges"].is_array())
      for (const auto& v : j["marginal_edges"]) truth.marginal_edges.push_back(v.is_number() && v.get<int>() != 0);
    const std::string file = j["file"].get<std::string>();
    Landmarks det;
    if (!o.detections.empty()) {
      auto it = given.find(file);
      if (it == given.end()) {
        reportError(o.detections, "no detections for " + file);
        ++failures;
        continue;
      }
      det = it->second;
    } else {
      double t_us;
      int beams;
      s = ex.process((fs::path(o.dir) / file).string(), det, t_us, beams);
      if (!s.ok()) {
        reportError(file, s.message);
        ++failures;
        continue;
      }
    }
    evaluation.add(truth, det);
  }
  for (const auto& l : evaluation.log()) std::cout << l << "\n";
  std::cout << evaluation.table();
  if (!o.json_out.empty()) {
    std::ofstream js(o.json_out);
    js << evaluation.json() << "\n";
  }
  return failures ? 2 : 0;
}

}  // namespace

void setupEvaluate(CLI::App& app) {
  auto o = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand("evaluate", "match landmarks to simulated ground truth and print Table I statistics");
  cmd->add_option("dir", o->dir, "directory written by 'scanfeat simulate'")->required();
  cmd->add_option("--detections", o->detections, "JSON Lines from 'scanfeat extract' (default: extract here)");
  cmd->add_option("--json", o->json_out, "also write the statistics as JSON to this file");
  cmd->add_flag("--misses", o->misses, "list every missed landmark and false positive");
  o->params.add(*cmd);
  cmd->callback([o]() {
    const int rc = runEvaluate(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
